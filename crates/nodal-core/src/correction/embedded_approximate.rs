//! Approximate compatibility with boundary points: the coupled system of
//! [`correct_exact_embedded`](super::correct_exact_embedded) solved only until the defect
//! reaches a target (`docs/theory.md` §3–4).
//!
//! As in the fitted case, `∇̃_i u = ∇_i u + Σ_j λ_ij r_ij(u)` with `λ_ij = W_ij M_iᵀ r_ij(μ)`
//! is linearly consistent with the pattern of `∇` for *any* multipliers `μ`, and the corrected
//! defect is affine in them, `C̃ = C + S μ` with `S = Σ_i (R_iᵀ diag_j(W_ij) R_i) ⊗ (M_i M_iᵀ)`:
//! the residual of `S μ = −C` is `−C̃`, so `‖∇̃*1‖_L2² = Σ_j |C̃_j|² / V_j` (over every node,
//! the pinned ones included) is read off the iteration. The iteration is the fitted one
//! ([`correct_approximate_with`](super::correct_approximate_with)) with the
//! node metric `M_i M_iᵀ` in place of `V_i² I`: `S` is applied matrix-free (two gathers over
//! the pairs, nothing assembled), and since `M_i M_iᵀ` couples the components the `D` fields of
//! `μ` form one system of `D N` unknowns with shared Krylov scalars.

use nalgebra::SMatrix;

use super::approximate::{iterate, CompatibilityOperator, MatrixVolumeProducts, Solver};
use super::embedded_exact::{check_lengths, check_matrix_volumes, embedded_corrected_coefficients};
use super::pinned::reduced_numbering;
use super::{Correction, CorrectionError};
use crate::neighbours::Neighbours;
use crate::operator::{reverse_pairs, Gradient};
use crate::Point;

/// Corrects a linearly consistent `gradient` of an embedded cloud until
/// `‖∇̃*1‖_L2 ≤ tolerance` (or `max_iterations` Krylov steps of `solver`): `c` holds the
/// uncorrected embedded compatibility vectors, `w` the `W_ij`, `matrix_volumes` the `M_i`,
/// `volumes` the `V_i` of the norm. Non-convergence is not an error (`converged: false`).
///
/// # Errors
/// [`CorrectionError::LengthMismatch`], [`CorrectionError::SingularMatrixVolume`], and those of
/// a gradient that is not linearly consistent or a body that cannot be pinned.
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
) -> Result<Correction<D>, CorrectionError> {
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
    Ok(Correction::approximate(gradient, solution, tolerance))
}
