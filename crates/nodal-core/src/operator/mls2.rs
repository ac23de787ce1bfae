//! Order-2 moving least squares, diffuse derivative: the gradient that is exact on quadratic
//! fields (Nayroles, Touzot & Villon 1992, Comput. Mech. 10, with a quadratic basis).

use nalgebra::{DMatrix, DVector};

use super::{OperatorError, Stencil};
use crate::kernel::MAX_MOMENT_CONDITION;
use crate::Point;

/// The quadratic monomials of `D` coordinates: `D (D + 1) / 2` of them.
const fn quadratic_terms(d: usize) -> usize {
    d * (d + 1) / 2
}

/// The scaled basis `p(d) = [1, d/ℓ, (d_a d_b)/ℓ² for a ≤ b]` at `d = x_j − x_i`.
fn basis<const D: usize>(d: &Point<D>, inverse_length: f64, out: &mut DVector<f64>) {
    let s = d * inverse_length;
    out[0] = 1.0;
    let mut k = 1;
    for a in 0..D {
        out[k] = s[a];
        k += 1;
    }
    for a in 0..D {
        for b in a..D {
            out[k] = s[a] * s[b];
            k += 1;
        }
    }
}

/// MLS2 row: with the basis `p_j = [1, x_j − x_i, (x_j − x_i) ⊗ (x_j − x_i) (upper triangle)]`
/// and `M_i = Σ_{j∈N(i)∪{i}} W_ij p_j p_jᵀ` (the self term `p_i = [1, 0, 0]`, weight `W(0)`),
/// `a_ij` = rows `2..D+1` of `M_i⁻¹ p_j W_ij`: the gradient at `x_i` of the local weighted
/// least-squares quadratic fit.
///
/// Quadratically consistent: `Σ_j a_ij q(x_j − x_i) = ∇q(0)` for every polynomial `q` of degree
/// at most 2 with `q(0) = 0`, so `∇_i u` is exact on quadratic `u` (for a linear `u` this is
/// `Σ_j a_ij ⊗ (x_j − x_i) = I`, as for [`mls_row`](super::mls_row)). The basis is scaled by the
/// distance `ℓ` to the farthest neighbour, which leaves `a_ij` unchanged but makes `κ(M_i)`
/// independent of the unit of length.
///
/// # Errors
/// [`OperatorError::SingularQuadraticFit`] if `M_i` is singular or its Frobenius condition
/// exceeds [`MAX_MOMENT_CONDITION`]: fewer than `D + D(D+1)/2` weighted neighbours in general
/// position, or fewer than three distinct positions along an axis (a section two particles
/// thick).
///
/// # Panics
/// If `out` is shorter than the stencil.
pub fn mls2_row<const D: usize>(
    stencil: &Stencil<'_, D>,
    out: &mut [Point<D>],
) -> Result<(), OperatorError> {
    let m = 1 + D + quadratic_terms(D);
    let length = stencil
        .pairs()
        .map(|(_, d, _, _, _)| d.norm())
        .fold(0.0, f64::max);
    let singular = |condition| OperatorError::SingularQuadraticFit {
        node: stencil.node,
        condition,
        needed: m - 1,
    };
    if length <= 0.0 {
        return Err(singular(f64::INFINITY));
    }
    let inverse_length = 1.0 / length;
    let mut p = DVector::<f64>::zeros(m);
    let mut moment = DMatrix::<f64>::zeros(m, m);
    moment[(0, 0)] = stencil.self_value;
    for (_, d, _, w, _) in stencil.pairs() {
        basis(&d, inverse_length, &mut p);
        moment.ger(w, &p, &p, 1.0);
    }
    let inverse = moment
        .clone()
        .try_inverse()
        .ok_or_else(|| singular(f64::INFINITY))?;
    let condition = moment.norm() * inverse.norm();
    if !(condition.is_finite() && condition <= MAX_MOMENT_CONDITION) {
        return Err(singular(condition));
    }
    let rows = inverse.rows(1, D) * inverse_length;
    for ((_, d, _, w, _), a) in stencil.pairs().zip(out.iter_mut()) {
        basis(&d, inverse_length, &mut p);
        let g = &rows * &p;
        *a = Point::<D>::from_fn(|k, _| g[k] * w);
    }
    Ok(())
}
