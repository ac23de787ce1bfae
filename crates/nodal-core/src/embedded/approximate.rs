//! Approximate compatibility with boundary points: the coupled system of
//! [`correct_exact_embedded`](super::correct_exact_embedded) solved only until the defect
//! reaches a target (`METHOD.md` §3–4).
//!
//! As in the fitted case, `∇̃_i u = ∇_i u + Σ_j λ_ij r_ij(u)` with `λ_ij = W_ij M_iᵀ r_ij(μ)`
//! is linearly consistent with the pattern of `∇` for *any* multipliers `μ`, and the corrected
//! defect is affine in them, `C̃ = C + S μ`: the residual of `S μ = −C` is `−C̃`, so
//! `‖∇̃*1‖_L2² = Σ_j |C̃_j|² / V_j` is read off the iteration (over the unpinned nodes; the
//! `D + 1` pinned ones per body are left out of the stopping test, and the caller measures the result).
//! Here `S` couples the components (`M_i M_iᵀ`), so the iteration runs on the `DN` unknowns at
//! once: conjugate residuals with a Jacobi preconditioner on the assembled reduced `S`, whose
//! products are serial sparse products over the stored lower triangle (deterministic).

use faer::sparse::SparseColMat;
use faer::Mat;
use nalgebra::SMatrix;

use super::correction::{embedded_corrected_coefficients, EmbeddedCompatibilityMatrix};
use super::EmbeddedError;
use crate::neighbours::Neighbours;
use crate::operator::Gradient;
use crate::Point;

/// An approximately compatible gradient of an embedded cloud and what it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct EmbeddedApproximate<const D: usize> {
    /// The corrected gradient (linearly consistent, same sparsity as the input).
    pub gradient: Gradient<D>,
    /// Multipliers `μ_j` (pinned nodes hold 0).
    pub multipliers: Vec<Point<D>>,
    /// Iterations (one product by `S` each).
    pub iterations: usize,
    /// Whether the monitored `‖∇̃*1‖_L2` reached the tolerance.
    pub converged: bool,
}

/// `y = S x` for the symmetric `S` stored as its lower triangle (diagonal included).
fn symmetric_product(lower: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    let (col_ptr, row_idx, values) = (
        lower.symbolic().col_ptr(),
        lower.symbolic().row_idx(),
        lower.val(),
    );
    for col in 0..x.len() {
        for k in col_ptr[col]..col_ptr[col + 1] {
            let (row, v) = (row_idx[k], values[k]);
            y[row] += v * x[col];
            if row != col {
                y[col] += v * x[row];
            }
        }
    }
    y
}

/// The diagonal of `S`.
fn diagonal(lower: &SparseColMat<usize, f64>) -> Vec<f64> {
    let (col_ptr, row_idx, values) = (
        lower.symbolic().col_ptr(),
        lower.symbolic().row_idx(),
        lower.val(),
    );
    (0..lower.ncols())
        .map(|col| {
            (col_ptr[col]..col_ptr[col + 1])
                .filter(|&k| row_idx[k] == col)
                .map(|k| values[k])
                .sum()
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// Corrects a linearly consistent `gradient` of an embedded cloud until the monitored
/// `‖∇̃*1‖_L2 ≤ tolerance` (or `max_iterations`): `c` holds the uncorrected embedded
/// compatibility vectors, `w` the `W_ij`, `matrix_volumes` the `M_i`, `volumes` the `V_i` of the
/// norm. Non-convergence is not an error (`converged: false`).
///
/// # Errors
/// As [`EmbeddedCompatibilityMatrix::assemble`].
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
) -> Result<EmbeddedApproximate<D>, EmbeddedError> {
    let s = EmbeddedCompatibilityMatrix::assemble(points, neighbours, w, matrix_volumes, gradient)?;
    let rhs = s.right_hand_side(c);
    let size = rhs.nrows();
    // 1/V_j per reduced dof, for the norm of the defect.
    let mut weight = vec![0.0; size];
    for (j, slot) in s.reduced.iter().enumerate() {
        if let Some(k) = slot {
            weight[D * k..D * k + D].fill(1.0 / volumes[j]);
        }
    }
    let defect = |r: &[f64]| {
        r.iter()
            .zip(&weight)
            .map(|(r, w)| r * r * w)
            .sum::<f64>()
            .sqrt()
    };
    let inverse_diagonal: Vec<f64> = diagonal(&s.lower).iter().map(|d| 1.0 / d).collect();
    let precondition = |r: &[f64]| -> Vec<f64> {
        r.iter()
            .zip(&inverse_diagonal)
            .map(|(r, d)| r * d)
            .collect()
    };
    let mut mu = vec![0.0; size];
    let mut r: Vec<f64> = (0..size).map(|k| rhs[(k, 0)]).collect();
    let mut z = precondition(&r);
    let mut p = z.clone();
    let mut sz = symmetric_product(&s.lower, &z);
    let mut sp = sz.clone();
    let mut zsz = dot(&z, &sz);
    let mut iterations = 0;
    while defect(&r) > tolerance && iterations < max_iterations && zsz > 0.0 {
        let psp = precondition(&sp);
        let alpha = zsz / dot(&sp, &psp);
        for k in 0..size {
            mu[k] += alpha * p[k];
            r[k] -= alpha * sp[k];
            z[k] -= alpha * psp[k];
        }
        iterations += 1;
        sz = symmetric_product(&s.lower, &z);
        let zsz_new = dot(&z, &sz);
        let beta = zsz_new / zsz;
        for k in 0..size {
            p[k] = z[k] + beta * p[k];
            sp[k] = sz[k] + beta * sp[k];
        }
        zsz = zsz_new;
    }
    let converged = defect(&r) <= tolerance;
    let solution = Mat::<f64>::from_fn(size, 1, |k, _| mu[k]);
    let multipliers = s.expand::<D>(&solution);
    let gradient = embedded_corrected_coefficients(
        points,
        neighbours,
        w,
        matrix_volumes,
        gradient,
        &multipliers,
    );
    Ok(EmbeddedApproximate {
        gradient,
        multipliers,
        iterations,
        converged,
    })
}
