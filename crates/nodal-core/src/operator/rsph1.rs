//! Corrected SPH gradient (Randles & Libersky 1996, CMAME 139; Bonet & Lok 1999, CMAME 180).

use nalgebra::SMatrix;

use super::{OperatorError, Stencil};
use crate::Point;

/// RSPH1 row: `a_ij = V_j B_i ∇W_ij`, `B_i = [Σ_{j∈N(i)} V_j ∇W_ij ⊗ (x_j − x_i)]⁻¹`
/// (`a ⊗ b = a bᵀ`), i.e. `∇_i u = B_i Σ_j V_j (u_j − u_i) ∇W_ij`.
///
/// Linearly consistent exactly: `Σ_j a_ij ⊗ (x_j − x_i) = B_i Σ_j V_j ∇W_ij (x_j − x_i)ᵀ = I`
/// (no transpose: the correction multiplies `∇W_ij` from the left).
///
/// # Errors
/// [`OperatorError::SingularMoment`] if `B_i⁻¹` is singular or its condition exceeds
/// [`MAX_MOMENT_CONDITION`](crate::kernel::MAX_MOMENT_CONDITION) (fewer than `D` weighted
/// neighbours in general position).
///
/// # Panics
/// If `out` is shorter than the stencil.
pub fn rsph1_row<const D: usize>(
    stencil: &Stencil<'_, D>,
    out: &mut [Point<D>],
) -> Result<(), OperatorError> {
    let moment = stencil
        .pairs()
        .fold(SMatrix::<f64, D, D>::zeros(), |m, (_, d, vj, _, dw)| {
            m + (dw * vj) * d.transpose()
        });
    let b = stencil.checked_inverse(moment)?;
    for ((_, _, vj, _, dw), a) in stencil.pairs().zip(out.iter_mut()) {
        *a = b * (dw * vj);
    }
    Ok(())
}
