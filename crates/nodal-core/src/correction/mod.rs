//! Compatibility corrections: the least change of a linearly consistent gradient that makes it
//! compatible, `C̃_j = 0` (`docs/theory.md` §3–4).
//!
//! Every correction writes the corrected gradient as `∇̃_i u = ∇_i u + Σ_j λ_ij r_ij(u)` with
//! `r_ij(u) = u_j − u_i − ∇_i u·(x_j − x_i)`, so linear consistency and the sparsity pattern are
//! kept, and finds the multipliers `μ` of `S μ = −C`, with `D + 1` nodes pinned per body
//! (`pinned`). Both read a [`CorrectionInput`] and return a [`Correction`] or a
//! [`CorrectionError`]:
//!
//! - [`correct_exact`]: sparse Cholesky of the reduced `S` ([`CompatibilityMatrix`]);
//! - [`correct_approximate`]: Krylov iterations until `‖∇̃*1‖_L2 ≤ tolerance`, matrix-free.
//!
//! The cloud is fitted (boundary terms at nodes, node metric `V_i² I` in `S`) or embedded
//! (boundary points, `input.matrix_volumes` given, node metric `M_i M_iᵀ`, which couples the
//! components): the metric (`metric`) is the only difference.

mod approximate;
mod error;
mod exact;
mod input;
mod metric;
mod pinned;

pub use approximate::{correct_approximate, Krylov, Preconditioner, Solver};
pub use error::CorrectionError;
pub use exact::{correct_exact, corrected_coefficients, CompatibilityMatrix};
pub use input::{CorrectionInput, MAX_MATRIX_VOLUME_CONDITION};

use crate::operator::Gradient;
use crate::Point;

/// A corrected gradient and what the correction cost: the result of every correction, fitted or
/// embedded, exact or approximate.
#[derive(Clone, Debug, PartialEq)]
pub struct Correction<const D: usize> {
    /// The corrected gradient `∇̃` (linearly consistent, same sparsity as the input).
    pub gradient: Gradient<D>,
    /// Multipliers `μ_j ∈ R^D`, one per node (pinned nodes hold 0); component `c` over the
    /// nodes is the field `μ^c` of the fitted corrections.
    pub multipliers: Vec<Point<D>>,
    /// Non-zeros of the factored (reduced, lower) matrix `S`: exact corrections only.
    pub matrix_nonzeros: Option<usize>,
    /// Krylov iterations (one product by `S` each, not counting set-up and the final check):
    /// approximate corrections only.
    pub iterations: Option<usize>,
    /// `‖∇̃*1‖_L2 = sqrt(Σ_j |C̃_j|² / V_j)` of the result, from the true residual `C + S μ`:
    /// approximate corrections only (the exact ones do not measure it).
    pub compat_error_l2: Option<f64>,
    /// Whether the target was met: always for the exact corrections; `compat_error_l2 ≤
    /// tolerance` for the approximate ones (false: `max_iterations` was reached first).
    pub converged: bool,
}

impl<const D: usize> Correction<D> {
    /// The result of a factorisation of `S` with `matrix_nonzeros` non-zeros.
    fn exact(gradient: Gradient<D>, multipliers: Vec<Point<D>>, matrix_nonzeros: usize) -> Self {
        Self {
            gradient,
            multipliers,
            matrix_nonzeros: Some(matrix_nonzeros),
            iterations: None,
            compat_error_l2: None,
            converged: true,
        }
    }

    /// The result of the Krylov iteration `solution` stopped at `tolerance`.
    fn approximate(
        gradient: Gradient<D>,
        solution: approximate::Solution<D>,
        tolerance: f64,
    ) -> Self {
        Self {
            gradient,
            multipliers: solution.mu,
            matrix_nonzeros: None,
            iterations: Some(solution.iterations),
            compat_error_l2: Some(solution.defect),
            converged: solution.defect <= tolerance,
        }
    }
}

#[cfg(test)]
mod tests;
