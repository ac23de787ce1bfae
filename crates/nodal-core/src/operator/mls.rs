//! Order-1 moving least squares, diffuse derivative (Nayroles, Touzot & Villon 1992, Comput.
//! Mech. 10; Lancaster & Salkauskas 1981, Math. Comp. 37).

use super::{OperatorError, Stencil};
use crate::Point;

/// MLS row: with `p_j = [1, x_j − x_i]` and `M_i = Σ_{j∈N(i)∪{i}} W_ij p_j p_jᵀ` (the self term
/// `p_i = [1, 0]`, weight `W(0)`), `a_ij` = rows `2..D+1` of `M_i⁻¹ p_j W_ij`: the gradient of the
/// local weighted least-squares linear fit, evaluated at `x_i` (no volumes enter).
///
/// Computed without the `(D+1)×(D+1)` matrix, by block elimination of the constant: with
/// `d_j = x_j − x_i` (`d_i = 0`), `m_0 = Σ W_ij`, the weighted centroid `d̄ = Σ W_ij d_j / m_0`
/// and the Schur complement `S_i = Σ W_ij (d_j − d̄)(d_j − d̄)ᵀ` (sums over `N(i) ∪ {i}`), the
/// last `D` rows of `M_i⁻¹` are `[−S_i⁻¹ d̄, S_i⁻¹]`, hence `a_ij = W_ij S_i⁻¹ (d_j − d̄)`.
/// `M_i` is invertible iff `S_i` is (`m_0 ≥ W(0) > 0`). Linear consistency:
/// `Σ_j a_ij d_jᵀ = S_i⁻¹ Σ_j W_ij (d_j − d̄) d_jᵀ = S_i⁻¹ S_i = I`. The self coefficient
/// `−W(0) S_i⁻¹ d̄` equals `−Σ_{j∈N(i)} a_ij`, so the difference form is the same operator.
///
/// # Errors
/// [`OperatorError::SingularMoment`] if `S_i` is singular or its condition exceeds
/// [`MAX_MOMENT_CONDITION`](crate::kernel::MAX_MOMENT_CONDITION) (fewer than `D` weighted
/// neighbours in general position). `κ(S_i)` is the scale-free part of `κ(M_i)`, whose value also
/// depends on the unit of length.
///
/// # Panics
/// If `out` is shorter than the stencil.
pub fn mls_row<const D: usize>(
    stencil: &Stencil<'_, D>,
    out: &mut [Point<D>],
) -> Result<(), OperatorError> {
    let (m0, m1) = stencil.pairs().fold(
        (stencil.self_value, Point::<D>::zeros()),
        |(m0, m1), (_, d, _, w, _)| (m0 + w, m1 + d * w),
    );
    let centroid = m1 / m0;
    // Two passes (centred second moments) for accuracy; the self term sits at d = 0.
    let schur = stencil.pairs().fold(
        centroid * centroid.transpose() * stencil.self_value,
        |s, (_, d, _, w, _)| {
            let c = d - centroid;
            s + c * c.transpose() * w
        },
    );
    let inverse = stencil.checked_inverse(schur)?;
    for ((_, d, _, w, _), a) in stencil.pairs().zip(out.iter_mut()) {
        *a = inverse * ((d - centroid) * w);
    }
    Ok(())
}
