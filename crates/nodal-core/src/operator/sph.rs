//! Plain SPH gradient in difference form (Monaghan 1992, "Smoothed particle hydrodynamics",
//! ARAA 30; the difference form is his eq. 2.9 with `ρ_j/m_j = 1/V_j`).

use super::{OperatorError, Stencil};
use crate::Point;

/// SPH row: `a_ij = V_j ∇W_ij`, i.e. `∇_i u = Σ_j V_j (u_j − u_i) ∇W_ij`.
///
/// Zero-order consistent by construction, not linearly consistent (`Σ_j V_j ∇W_ij ⊗ x_ji ≠ I`
/// on irregular clouds and near the boundary). Never fails.
///
/// # Panics
/// If `out` is shorter than the stencil.
pub fn sph_row<const D: usize>(
    stencil: &Stencil<'_, D>,
    out: &mut [Point<D>],
) -> Result<(), OperatorError> {
    for ((_, _, vj, _, dw), a) in stencil.pairs().zip(out.iter_mut()) {
        *a = dw * vj;
    }
    Ok(())
}
