//! Approximate compatibility with boundary points: the coupled system of
//! [`correct_exact_embedded`](super::correct_exact_embedded) solved only until the defect
//! reaches a target (`docs/theory.md` §3–4).
//!
//! As in the fitted case, `∇̃_i u = ∇_i u + Σ_j λ_ij r_ij(u)` with `λ_ij = W_ij M_iᵀ r_ij(μ)`
//! is linearly consistent with the pattern of `∇` for *any* multipliers `μ`, and the corrected
//! defect is affine in them, `C̃ = C + S μ` with `S = Σ_i (R_iᵀ diag_j(W_ij) R_i) ⊗ (M_i M_iᵀ)`:
//! the residual of `S μ = −C` is `−C̃`, so `‖∇̃*1‖_L2² = Σ_j |C̃_j|² / V_j` (over every node,
//! the pinned ones included) is read off the iteration. The iteration is the fitted one
//! ([`operator::correct_approximate_with`](crate::operator::correct_approximate_with)) with the
//! node metric `M_i M_iᵀ` in place of `V_i² I`: `S` is applied matrix-free (two gathers over
//! the pairs, nothing assembled), and since `M_i M_iᵀ` couples the components the `D` fields of
//! `μ` form one system of `D N` unknowns with shared Krylov scalars.

use nalgebra::SMatrix;

use super::correction::{check_lengths, check_matrix_volumes, embedded_corrected_coefficients};
use super::EmbeddedError;
use crate::neighbours::Neighbours;
use crate::operator::{
    iterate, reduced_numbering, reverse_pairs, CompatibilityOperator, Gradient,
    MatrixVolumeProducts, Solver,
};
use crate::Point;

/// An approximately compatible gradient of an embedded cloud and what it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct EmbeddedApproximate<const D: usize> {
    /// The corrected gradient (linearly consistent, same sparsity as the input).
    pub gradient: Gradient<D>,
    /// Multipliers `μ_j` (pinned nodes hold 0).
    pub multipliers: Vec<Point<D>>,
    /// Krylov iterations (one product by `S` each, not counting set-up and the final check).
    pub iterations: usize,
    /// `‖∇̃*1‖_L2 = sqrt(Σ_j |C̃_j|² / V_j)` of the result, from the true residual `C + S μ`.
    pub compat_error_l2: f64,
    /// Whether `compat_error_l2 ≤ tolerance` (false: `max_iterations` was reached first).
    pub converged: bool,
}

/// Corrects a linearly consistent `gradient` of an embedded cloud until
/// `‖∇̃*1‖_L2 ≤ tolerance` (or `max_iterations` Krylov steps of `solver`): `c` holds the
/// uncorrected embedded compatibility vectors, `w` the `W_ij`, `matrix_volumes` the `M_i`,
/// `volumes` the `V_i` of the norm. Non-convergence is not an error (`converged: false`).
///
/// # Errors
/// [`EmbeddedError::LengthMismatch`], [`EmbeddedError::SingularMatrixVolume`], and the
/// [`CorrectionError`](crate::operator::CorrectionError)s of a gradient that is not linearly
/// consistent or a body that cannot be pinned.
#[allow(clippy::too_many_arguments)]
pub fn correct_approximate_embedded<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    w: &[f64],
    matrix_volumes: &[SMatrix<f64, D, D>],
    volumes: &[f64],
    gradient: &Gradient<D>,
    c: &[Point<D>],
    tolerance: f64,
    max_iterations: usize,
    solver: Solver,
) -> Result<EmbeddedApproximate<D>, EmbeddedError> {
    let extra = [
        ("volumes", volumes.len()),
        ("compatibility vectors", c.len()),
    ];
    check_lengths(
        points.len(),
        neighbours,
        w,
        matrix_volumes,
        gradient,
        &extra,
    )?;
    let pinned: Vec<bool> = reduced_numbering(points, neighbours, gradient)?
        .iter()
        .map(Option::is_none)
        .collect();
    check_matrix_volumes(matrix_volumes)?;
    let s = CompatibilityOperator {
        points,
        neighbours,
        w,
        volumes,
        metric: MatrixVolumeProducts::new(matrix_volumes),
        gradient,
        reverse: reverse_pairs(neighbours),
    };
    let solution = iterate(&s, c, &pinned, solver, tolerance, max_iterations);
    let gradient = embedded_corrected_coefficients(
        points,
        neighbours,
        w,
        matrix_volumes,
        gradient,
        &solution.mu,
    );
    Ok(EmbeddedApproximate {
        gradient,
        multipliers: solution.mu,
        iterations: solution.iterations,
        compat_error_l2: solution.defect,
        converged: solution.defect <= tolerance,
    })
}
