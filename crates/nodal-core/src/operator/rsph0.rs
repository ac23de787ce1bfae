//! Shepard-renormalised SPH gradient ("order 0" renormalisation), in difference form.

use super::{OperatorError, Stencil};
use crate::Point;

/// RSPH0 row: the gradient of the Shepard-normalised kernel `W_ij / σ_i`,
/// `a_ij = V_j (∇W_ij/σ_i − W_ij ∇σ_i/σ_i²)`, with
/// `σ_i = V_i W(0) + Σ_{k∈N(i)} V_k W_ik` (self term included) and
/// `∇σ_i = Σ_{k∈N(i)} V_k ∇W_ik` (the self term has zero gradient).
///
/// Choice made here (`docs/theory.md` §2 leaves the slides' exact "order 0" variant open): the exact
/// gradient at `x = x_i` of the Shepard functions `ψ_j(x) = V_j W(|x − x_j|) / σ(x)`,
/// `σ(x) = Σ_k V_k W(|x − x_k|)`, i.e. `∇σ` is kept. The full (non-difference) form
/// `Σ_{j∈N(i)∪{i}} u_j ∇ψ_j(x_i)` is then already zero-order consistent, because `Σ_j ψ_j ≡ 1`;
/// writing it in difference form only removes the round-off. Other readings of "order 0"
/// (dividing the SPH gradient by `σ_i` without the `∇σ_i` term, or a pair-symmetric
/// normalisation `σ_ij`) are not offered.
/// Not linearly consistent. Never fails (`σ_i ≥ V_i W(0) > 0`).
///
/// # Panics
/// If `out` is shorter than the stencil.
pub fn rsph0_row<const D: usize>(
    stencil: &Stencil<'_, D>,
    out: &mut [Point<D>],
) -> Result<(), OperatorError> {
    let (sigma, grad_sigma) = stencil.pairs().fold(
        (
            stencil.volumes[stencil.node] * stencil.self_value,
            Point::<D>::zeros(),
        ),
        |(s, g), (_, _, vj, w, dw)| (s + vj * w, g + dw * vj),
    );
    let inv = 1.0 / sigma;
    let shift = grad_sigma * inv;
    for ((_, _, vj, w, dw), a) in stencil.pairs().zip(out.iter_mut()) {
        *a = (dw - shift * w) * (vj * inv);
    }
    Ok(())
}
