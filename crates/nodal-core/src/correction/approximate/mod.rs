//! Approximate compatibility: the correction of [`correct_exact`](super::correct_exact) solved
//! only until the defect `‖∇̃*1‖_L2` reaches a target (`docs/theory.md` §3, "approximate
//! compatibility").
//!
//! The corrected gradient is `∇̃_i u = ∇_i u + Σ_j λ_ij r_ij(u)` with `λ^c_ij = W_ij V_i r_ij(μ^c)`
//! for *any* multipliers `μ`, so linear consistency and the sparsity pattern hold whatever `μ`
//! is. The corrected defect is affine in `μ`:
//!
//! `C̃_j = Σ_i V_i Ã_ij − Γ_j = C_j + (S μ)_j`, `S = Σ_i V_i² R_iᵀ diag_j(W_ij) R_i`,
//!
//! so the residual of `S μ = −C` *is* `−C̃` and `‖∇̃*1‖_L2² = Σ_j |C̃_j|² / V_j` is read off the
//! iteration. [`correct_approximate`] runs a preconditioned Krylov method on `S` (applied
//! matrix-free, `D + 1` nodes pinned per body to remove the affine null space, `D` right-hand
//! sides at once; several bodies are handled as by [`correct_exact`](super::correct_exact)) and
//! stops as soon as that norm is below the tolerance; then it forms `∇̃` once.
//!
//! The slides' target is `‖∇̃*1‖ = O(1)` instead of the `O(h^-1)` of the classical gradients.
//! Cost per iteration: two gathers over the pairs, about the cost of two gradient evaluations.
//!
//! # Measured cost (ignored test `approximate_versus_exact_table`, release, 2 cores)
//!
//! Fitted ±25 % jittered unit box, seed 1, exact boundary weights and volumes; "exact" is
//! [`correct_exact`](super::correct_exact) (assembly + sparse Cholesky + solve + `∇̃`), the
//! other columns the whole [`correct_approximate`] call, seconds (iterations). CG = conjugate
//! gradients, CR = conjugate residuals. Timings on a shared machine vary by about ±30 %.
//!
//! | cloud | h | N | ‖∇*1‖ | exact s | CG Jacobi ≤ 1 | CG Jacobi ≤ 0.1 | CR Jacobi ≤ 1 | CR Jacobi ≤ 0.1 |
//! |---|---|---|---|---|---|---|---|---|
//! | 2D RSPH1 | 0.05 | 441 | 8.2 | 0.011 | 0.001 (5) | 0.014 (87) | 0.001 (4) | 0.025 (117) |
//! | 2D RSPH1 | 0.025 | 1681 | 15.8 | 0.038 | 0.005 (10) | 0.107 (285) | 0.005 (7) | 0.175 (313) |
//! | 2D RSPH1 | 0.0125 | 6561 | 31.3 | 0.189 | 0.045 (16) | 0.683 (303) | 0.029 (10) | 0.780 (350) |
//! | 2D RSPH1 | 0.00625 | 25921 | 61.1 | 1.171 | 0.282 (26) | 3.454 (380) | 0.167 (14) | 3.020 (344) |
//! | 2D MLS | 0.05 | 441 | 5.3 | 0.014 | 0.001 (3) | 0.021 (87) | 0.002 (3) | 0.027 (96) |
//! | 2D MLS | 0.025 | 1681 | 11.2 | 0.047 | 0.004 (8) | 0.041 (89) | 0.005 (5) | 0.024 (38) |
//! | 2D MLS | 0.0125 | 6561 | 23.0 | 0.215 | 0.028 (13) | 0.363 (176) | 0.023 (8) | 0.127 (70) |
//! | 2D MLS | 0.00625 | 25921 | 45.8 | 0.921 | 0.433 (24) | 3.899 (285) | 0.168 (13) | 0.860 (87) |
//! | 3D RSPH1 | 0.1 | 1331 | 5.0 | 0.271 | 0.013 (3) | 0.254 (105) | 0.016 (3) | 0.309 (121) |
//!
//! 3D RSPH1 at h = 0.05 (N = 9261, ≈ 590 non-zeros per row of `S`): the exact correction had
//! not finished after 8 minutes (part of it alongside a compilation), so that row is missing.
//!
//! Without preconditioner the iteration counts are 10–50 % higher. To `1e-6 ×` the initial
//! defect (h = 0.05, 0.025) every variant needs ≈ 290–380 and ≈ 1000–1200 iterations: the
//! `h^-2` growth of `sqrt(cond S)`, 6–15 times the exact correction's time. Hence the default:
//! conjugate residuals (the method that minimises the residual in a norm close to the stopping
//! norm, so it reaches a loose target first) with Jacobi (free, and it fixes the weaker rows of
//! the boundary nodes). Reaching `‖∇̃*1‖ ≤ 1` costs 3–16 % of the exact correction in 2D and
//! grows slowly with `1/h` (14 iterations at h = 0.00625); `≤ 0.1` is cheaper than the exact
//! correction only for MLS. Open: a preconditioner that fixes the `h^-4` conditioning
//! (multigrid, additive Schwarz on stencil patches).
//!
//! The same iteration serves embedded clouds with boundary points (`matrix_volumes` given): there
//! the node metric `V_i² I` of `S` becomes `M_i M_iᵀ` ([`NodeMetric`]), which couples the
//! components, so the `D` fields of `μ` form one system of `D N` unknowns with shared Krylov
//! scalars (`λ_ij = W_ij M_iᵀ r_ij(μ)`, `C̃ = C + S μ` as in the fitted case).

mod cg;
pub(crate) mod operator;

use super::metric::{MatrixVolumeProducts, NodeMetric, SquaredVolumes};
use super::{corrected_coefficients, Correction, CorrectionError, CorrectionInput};
use crate::Point;
pub use cg::Krylov;
pub(crate) use cg::Solution;
pub(crate) use operator::CompatibilityOperator;

/// How [`correct_approximate`] solves `S μ = −C`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Solver {
    /// The Krylov method.
    pub method: Krylov,
    /// Its preconditioner.
    pub preconditioner: Preconditioner,
}

/// The preconditioner `P ≈ S⁻¹` of the Krylov method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Preconditioner {
    /// `P = I`: plain CG.
    Identity,
    /// `P = diag(S)⁻¹`, with `S_jj` computed in closed form from the pairs.
    #[default]
    Jacobi,
}

/// Corrects a linearly consistent gradient until `‖∇̃*1‖_L2 ≤ tolerance` (or `max_iterations`
/// Krylov steps of `solver`), on a fitted or an embedded cloud (the boundary weights enter only
/// through the defects `input.c`). Non-convergence is not an error: the result says
/// `converged: false` and carries the defect reached. The tolerance is reachable for every
/// value only if the geometric precondition holds.
///
/// # Errors
/// As [`CorrectionInput`]'s checks: lengths, a gradient that is not linearly consistent
/// (tolerance 1e-8), a body that cannot be pinned, a singular matrix volume.
///
/// # Panics
/// If the stencils are not symmetric.
pub fn correct_approximate<const D: usize>(
    input: &CorrectionInput<'_, D>,
    tolerance: f64,
    max_iterations: usize,
    solver: Solver,
) -> Result<Correction<D>, CorrectionError> {
    let pinned: Vec<bool> = input
        .reduced_numbering()?
        .iter()
        .map(Option::is_none)
        .collect();
    let solution = match input.matrix_volumes {
        None => {
            let s = CompatibilityOperator::new(input, SquaredVolumes(input.volumes));
            iterate(&s, input.c, &pinned, solver, tolerance, max_iterations)
        }
        Some(m) => {
            let s = CompatibilityOperator::new(input, MatrixVolumeProducts::new(m));
            iterate(&s, input.c, &pinned, solver, tolerance, max_iterations)
        }
    };
    let gradient = corrected_coefficients(input, &solution.mu);
    Ok(Correction::approximate(gradient, solution, tolerance))
}

/// `solver` on `S μ = −C` with `μ = 0` on the `pinned` nodes until `‖∇̃*1‖_L2 ≤ tolerance` or
/// `max_iterations` iterations, for any node metric (fitted and embedded corrections).
pub(crate) fn iterate<const D: usize, P: NodeMetric<D>>(
    s: &CompatibilityOperator<'_, D, P>,
    c: &[Point<D>],
    pinned: &[bool],
    solver: Solver,
    tolerance: f64,
    max_iterations: usize,
) -> Solution<D> {
    let inverse_diagonal: Vec<Point<D>> = match solver.preconditioner {
        Preconditioner::Identity => vec![Point::<D>::repeat(1.0); c.len()],
        Preconditioner::Jacobi => s.diagonal().iter().map(|d| d.map(|d| 1.0 / d)).collect(),
    };
    let precondition = |r: &[Point<D>]| -> Vec<Point<D>> {
        r.iter()
            .zip(&inverse_diagonal)
            .map(|(r, d)| r.component_mul(d))
            .collect()
    };
    cg::solve(
        solver.method,
        s,
        c,
        pinned,
        precondition,
        tolerance,
        max_iterations,
    )
}
