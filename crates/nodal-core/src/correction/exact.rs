//! The exact compatibility correction (Pierrot & Fougeron 2015; `docs/theory.md` §3).
//!
//! Every linearly consistent gradient on the same stencils reads
//! `∇̃_i u = ∇_i u + Σ_{j∈N(i)} λ_ij r_ij(u)` with `r_ij(u) = u_j − u_i − ∇_i u·(x_j − x_i)`
//! (`r_ij` vanishes on affine fields, so linear consistency and sparsity are kept). The
//! correction picks the `λ_ij ∈ R^D` of least weighted norm `Σ_ij |λ_ij|² / W_ij` such that the
//! corrected operator is compatible, `C̃_j = Σ_i V_i Ã_ij − Γ_j = 0` for every node `j`. With one
//! multiplier field `μ^c` per component, `λ^c_ij = W_ij V_i r_ij(μ^c)`, and the multipliers solve
//! `S μ^c = −C^c`, `S = Σ_i V_i² R_iᵀ diag_j(W_ij) R_i`, `(R_i u)_j = r_ij(u)`:
//! D systems with one symmetric positive semi-definite matrix whose null space is the affine
//! functions on each body.
//!
//! **Several bodies.** The bodies `B_k` are the connected components of the stencil graph
//! ([`Bodies`]). No stencil joins two bodies, so `S` is block diagonal over them and its null
//! space is the fields affine on each body separately (`(D + 1) × bodies` dimensions). The
//! systems are solvable iff `−C^c` is orthogonal to it, that is iff the geometric precondition
//! holds on every body: `Σ_{j∈B_k} Γ_j = 0`, `Σ_{j∈B_k} Γ_j ⊗ x_j = (Σ_{i∈B_k} V_i) I` (summing
//! `C_j u_j` over `B_k` for `u = 1` and `u = x`, with `u = 0` on the other bodies). The null space
//! is removed by pinning `D + 1` nodes in general position in every body (`μ = 0` there), and
//! the reduced matrix, symmetric positive definite, is factored once by faer's sparse Cholesky.
//! A connected cloud is one body, and the pinned nodes are then those of a single-body choice.
//!
//! In difference form the corrected coefficients are `ã_ik = (I − Λ_i) a_ik + λ_ik` with
//! `Λ_i = Σ_j λ_ij ⊗ (x_j − x_i)`.
//!
//! [`Bodies`]: crate::neighbours::Bodies

use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use nalgebra::{DMatrix, SMatrix};
use rayon::prelude::*;

use super::pinned::reduced_numbering;
use super::{Correction, CorrectionError};
use crate::neighbours::Neighbours;
use crate::operator::Gradient;
use crate::Point;

/// Local node list `[i, N(i)…]` and the dense `|N(i)| × (|N(i)| + 1)` matrix `R_i` with
/// `(R_i u)_p = u_{j_p} − u_i − ∇_i u·(x_{j_p} − x_i)` on local values.
pub(crate) fn local_residual_matrix<const D: usize>(
    i: usize,
    points: &[Point<D>],
    neighbours: &Neighbours,
    gradient: &Gradient<D>,
) -> DMatrix<f64> {
    let row = neighbours.neighbours(i);
    let start = neighbours.offsets()[i];
    let a = &gradient.coefficients[start..start + row.len()];
    let a_ii: Point<D> = -a.iter().sum::<Point<D>>();
    let m = row.len();
    let mut r = DMatrix::<f64>::zeros(m, m + 1);
    for (p, &j) in row.iter().enumerate() {
        let d = points[j as usize] - points[i];
        r[(p, 0)] = -1.0 - a_ii.dot(&d);
        for (q, aq) in a.iter().enumerate() {
            r[(p, q + 1)] = -aq.dot(&d);
        }
        r[(p, p + 1)] += 1.0;
    }
    r
}

/// The reduced compatibility matrix: `S` with the rows and columns of `D + 1` pinned nodes per
/// body removed (lower triangle, faer CSC), which is symmetric positive definite.
#[derive(Clone, Debug)]
pub struct CompatibilityMatrix {
    /// Lower triangle of the reduced `S`.
    pub lower: SparseColMat<usize, f64>,
    /// Reduced index of each node, `None` for a pinned node.
    pub reduced: Vec<Option<usize>>,
}

impl CompatibilityMatrix {
    /// Assembles `S = Σ_i V_i² R_iᵀ diag_j(W_ij) R_i` from the local matrices `R_i`, in parallel
    /// (each node's local block is computed independently; faer sums the duplicates).
    ///
    /// # Errors
    /// [`CorrectionError`] for a gradient that is not linearly consistent (tolerance 1e-8) or a
    /// body that cannot be pinned ([`CorrectionError::Degenerate`]).
    pub fn assemble<const D: usize>(
        points: &[Point<D>],
        neighbours: &Neighbours,
        w: &[f64],
        volumes: &[f64],
        gradient: &Gradient<D>,
    ) -> Result<Self, CorrectionError> {
        let n = points.len();
        let reduced = reduced_numbering(points, neighbours, gradient)?;
        let size = reduced.iter().flatten().count();
        let triplets: Vec<Triplet<usize, usize, f64>> = (0..n)
            .into_par_iter()
            .flat_map_iter(|i| {
                let r = local_residual_matrix(i, points, neighbours, gradient);
                let row = neighbours.neighbours(i);
                let start = neighbours.offsets()[i];
                let weights = &w[start..start + row.len()];
                let scale = volumes[i] * volumes[i];
                // S_local = V_i² R_iᵀ diag(W) R_i.
                let mut wr = r.clone();
                for (p, wp) in weights.iter().enumerate() {
                    wr.row_mut(p).scale_mut(*wp * scale);
                }
                let local = r.transpose() * wr;
                let global = |q: usize| if q == 0 { i } else { row[q - 1] as usize };
                let m = row.len() + 1;
                let mut out = Vec::with_capacity(m * (m + 1) / 2);
                for q in 0..m {
                    let Some(gq) = reduced[global(q)] else {
                        continue;
                    };
                    for s in 0..m {
                        if let Some(gs) = reduced[global(s)] {
                            if gs >= gq {
                                out.push(Triplet::new(gs, gq, local[(s, q)]));
                            }
                        }
                    }
                }
                out
            })
            .collect();
        let lower = SparseColMat::<usize, f64>::try_new_from_triplets(size, size, &triplets)
            .map_err(|e| CorrectionError::Factorisation(format!("{e:?}")))?;
        Ok(Self { lower, reduced })
    }

    /// The right-hand sides `−C^c` on the reduced numbering, one column per component.
    pub fn right_hand_sides<const D: usize>(&self, c: &[Point<D>]) -> Mat<f64> {
        let size = self.lower.nrows();
        let mut rhs = Mat::<f64>::zeros(size, D);
        for (cj, slot) in c.iter().zip(&self.reduced) {
            if let Some(k) = slot {
                for comp in 0..D {
                    rhs[(*k, comp)] = -cj[comp];
                }
            }
        }
        rhs
    }

    /// Multiplier fields `μ^c` on all nodes from a reduced solution (pinned nodes hold 0).
    pub fn expand(&self, solution: &Mat<f64>) -> Vec<Vec<f64>> {
        (0..solution.ncols())
            .map(|comp| {
                self.reduced
                    .iter()
                    .map(|slot| slot.map_or(0.0, |k| solution[(k, comp)]))
                    .collect()
            })
            .collect()
    }
}

/// Corrects a linearly consistent `gradient` so that `C̃_j = Σ_i V_i Ã_ij − Γ_j = 0` (boundary
/// terms `Γ_j` at nodes: fitted clouds). `c` holds the uncorrected compatibility vectors `C_j`
/// and `w` the pair kernel values `W_ij`. The cloud may hold several bodies (module notes); the
/// geometric precondition must hold on each of them for the result to be compatible (otherwise
/// the residual `C̃` is what remains orthogonal to the pinning).
///
/// # Errors
/// [`CorrectionError`] for a gradient that is not linearly consistent (tolerance 1e-8), a body
/// that cannot be pinned ([`CorrectionError::Degenerate`]), or a failed factorisation.
pub fn correct_exact<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    w: &[f64],
    volumes: &[f64],
    gradient: &Gradient<D>,
    c: &[Point<D>],
) -> Result<Correction<D>, CorrectionError> {
    let s = CompatibilityMatrix::assemble(points, neighbours, w, volumes, gradient)?;
    let matrix_nonzeros = s.lower.compute_nnz();
    let llt = s
        .lower
        .sp_cholesky(Side::Lower)
        .map_err(|e| CorrectionError::Factorisation(format!("{e:?}")))?;
    let solution = llt.solve(&s.right_hand_sides(c));
    let multipliers = s.expand(&solution);
    let gradient = corrected_coefficients(points, neighbours, w, volumes, gradient, &multipliers);
    Ok(Correction::exact(
        gradient,
        by_node(&multipliers),
        matrix_nonzeros,
    ))
}

/// Multiplier fields `μ^c` (one per component) as one `μ_j ∈ R^D` per node.
fn by_node<const D: usize>(fields: &[Vec<f64>]) -> Vec<Point<D>> {
    let n = fields.first().map_or(0, Vec::len);
    (0..n)
        .map(|j| Point::<D>::from_fn(|comp, _| fields[comp][j]))
        .collect()
}

/// `ã_ik = (I − Λ_i) a_ik + λ_ik`, `λ^c_ij = W_ij V_i r_ij(μ^c)`, `Λ_i = Σ_j λ_ij ⊗ (x_j − x_i)`.
pub fn corrected_coefficients<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    w: &[f64],
    volumes: &[f64],
    gradient: &Gradient<D>,
    multipliers: &[Vec<f64>],
) -> Gradient<D> {
    let rows: Vec<Vec<Point<D>>> = (0..points.len())
        .into_par_iter()
        .map(|i| {
            let row = neighbours.neighbours(i);
            let start = neighbours.offsets()[i];
            let a = &gradient.coefficients[start..start + row.len()];
            let grad_mu: Vec<Point<D>> = multipliers
                .iter()
                .map(|mu| gradient.apply_at(neighbours, mu, i))
                .collect();
            let lambda: Vec<Point<D>> = row
                .iter()
                .enumerate()
                .map(|(p, &j)| {
                    let j = j as usize;
                    let d = points[j] - points[i];
                    Point::<D>::from_fn(|comp, _| {
                        let mu = &multipliers[comp];
                        w[start + p] * volumes[i] * (mu[j] - mu[i] - grad_mu[comp].dot(&d))
                    })
                })
                .collect();
            let big_lambda = row
                .iter()
                .zip(&lambda)
                .fold(SMatrix::<f64, D, D>::zeros(), |m, (&j, l)| {
                    m + l * (points[j as usize] - points[i]).transpose()
                });
            let keep = SMatrix::<f64, D, D>::identity() - big_lambda;
            a.iter()
                .zip(&lambda)
                .map(|(ak, lk)| keep * ak + lk)
                .collect()
        })
        .collect();
    Gradient {
        coefficients: rows.into_iter().flatten().collect(),
    }
}
