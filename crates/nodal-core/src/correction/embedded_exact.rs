//! The exact compatibility correction with extension (`docs/theory.md` §4; Fougeron & Aubry, CMAME
//! 343, 2019), derived as the fitted one of [`correct_exact`](super::correct_exact).
//!
//! **Unknowns.** Every linearly consistent gradient on the same stencils is
//! `∇̃_i u = ∇_i u + Σ_{j∈N(i)} λ_ij r_ij(u)`, `r_ij(u) = u_j − u_i − ∇_i u·(x_j − x_i)`,
//! `λ_ij ∈ R^D`. The embedded defect (see [`embedded_compatibility_vectors`])
//! of `∇̃`, as a linear map of `u`, is `C̃·u = C·u + Σ_i M_i Σ_j λ_ij r_ij(u)`, `C·u = Σ_j C_j u_j`.
//!
//! **Optimality.** Minimise `½ Σ_ij |λ_ij|²/W_ij` subject to `C̃·u = 0` for all `u`, that is
//! `e_c·C̃·δ_j = 0` for every component `c` and node `j`, with multipliers `μ_j ∈ R^D`
//! (`μ^c` the field of component `c`). The Lagrangian's stationarity in `λ_ij` gives
//! `λ_ij = W_ij M_iᵀ r_ij(μ)`, `r_ij(μ) = (r_ij(μ^c))_c ∈ R^D` (sign of `μ` chosen so).
//!
//! **System.** Substituting, the constraints read, for every vector field `ν` (`ν^c = u` in
//! component `c`, summed over `c`),
//! `s(ν, μ) := Σ_i Σ_j W_ij r_ij(ν)ᵀ (M_i M_iᵀ) r_ij(μ) = −Σ_j C_j·ν_j`,
//! a `DN × DN` system `S μ = −C` with `S = Σ_i (R_iᵀ diag_j(W_ij) R_i) ⊗ (M_i M_iᵀ)`
//! (Kronecker product; dof `(j, c)` numbered `D j + c`), `(R_i u)_j = r_ij(u)`. It couples the
//! components through `M_i M_iᵀ`; for `M_i = V_i I` it splits into the `D` fitted systems
//! `S_fit = Σ_i V_i² R_iᵀ diag(W) R_i`. `S` is symmetric positive semi-definite; when every
//! `M_i` is invertible its null space is the fields affine in each component on each body (the
//! connected components `B_k` of the stencil graph, [`Bodies`](crate::neighbours::Bodies):
//! `D(D + 1)` dimensions per body), and `−C` is orthogonal to it iff the geometric precondition
//! holds on every body (`Σ_{j∈B_k} C_j = −Σ_{b∈B_k} Γ_b`,
//! `Σ_{j∈B_k} C_j ⊗ x_j = V_k I − Σ_{b∈B_k} Γ_b ⊗ x_b`, `b ∈ B_k` when `i(b) ∈ B_k`,
//! `V_k = Σ_{i∈B_k} V_i`). The null space is removed by pinning all components of `D + 1` nodes
//! in general position per body (`μ = 0` there); the reduced matrix is symmetric positive
//! definite and factored by faer's sparse Cholesky.
//!
//! **Difference form.** `∇̃_i u = (I − Λ_i) ∇_i u + Σ_j λ_ij (u_j − u_i)`,
//! `Λ_i = Σ_j λ_ij ⊗ (x_j − x_i)`, so `ã_ik = (I − Λ_i) a_ik + λ_ik`. Linear consistency is kept:
//! `Σ_k ã_ik ⊗ (x_k − x_i) = (I − Λ_i) I + Λ_i = I`, and zero order by the difference form.
//!
//! [`embedded_compatibility_vectors`]: crate::embedded::embedded_compatibility_vectors

use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use nalgebra::SMatrix;
use rayon::prelude::*;

use super::exact::local_residual_matrix;
use super::pinned::reduced_numbering;
use super::{Correction, CorrectionError};
use crate::neighbours::Neighbours;
use crate::operator::Gradient;
use crate::Point;

/// Largest accepted Frobenius condition number of a matrix volume `M_i`.
pub const MAX_MATRIX_VOLUME_CONDITION: f64 = 1e10;

/// The reduced coupled matrix `S` of the embedded correction (module notes), lower triangle,
/// with all `D` components of `D + 1` pinned nodes per body removed.
#[derive(Clone, Debug)]
pub struct EmbeddedCompatibilityMatrix {
    /// Lower triangle of the reduced `S` (dof `(j, c)` at `D · reduced[j] + c`).
    pub lower: SparseColMat<usize, f64>,
    /// Reduced index of each node, `None` for a pinned node.
    pub reduced: Vec<Option<usize>>,
}

impl EmbeddedCompatibilityMatrix {
    /// Assembles `S = Σ_i (R_iᵀ diag_j(W_ij) R_i) ⊗ (M_i M_iᵀ)` node by node in parallel (faer
    /// sums the duplicates). `w` holds `W_ij` per pair, `matrix_volumes` the `M_i`.
    ///
    /// # Errors
    /// [`CorrectionError::NotLinearlyConsistent`] (tolerance 1e-8), [`CorrectionError::Degenerate`],
    /// [`CorrectionError::SingularMatrixVolume`] if some `M_i` is singular or
    /// `κ_F(M_i) > MAX_MATRIX_VOLUME_CONDITION`, [`CorrectionError::LengthMismatch`].
    pub fn assemble<const D: usize>(
        points: &[Point<D>],
        neighbours: &Neighbours,
        w: &[f64],
        matrix_volumes: &[SMatrix<f64, D, D>],
        gradient: &Gradient<D>,
    ) -> Result<Self, CorrectionError> {
        check_lengths(points.len(), neighbours, w, matrix_volumes, gradient, &[])?;
        let n = points.len();
        let reduced = reduced_numbering(points, neighbours, gradient)?;
        check_matrix_volumes(matrix_volumes)?;
        let size = reduced.iter().flatten().count() * D;
        let triplets: Vec<Triplet<usize, usize, f64>> = (0..n)
            .into_par_iter()
            .flat_map_iter(|i| {
                local_triplets(i, points, neighbours, w, matrix_volumes, gradient, &reduced)
            })
            .collect();
        let lower = SparseColMat::<usize, f64>::try_new_from_triplets(size, size, &triplets)
            .map_err(|e| CorrectionError::Factorisation(format!("{e:?}")))?;
        Ok(Self { lower, reduced })
    }

    /// The right-hand side `−C` on the reduced numbering (one column).
    pub fn right_hand_side<const D: usize>(&self, c: &[Point<D>]) -> Mat<f64> {
        let mut rhs = Mat::<f64>::zeros(self.lower.nrows(), 1);
        for (cj, slot) in c.iter().zip(&self.reduced) {
            if let Some(k) = slot {
                for comp in 0..D {
                    rhs[(D * k + comp, 0)] = -cj[comp];
                }
            }
        }
        rhs
    }

    /// Multipliers `μ_j` on all nodes from a reduced solution (pinned nodes hold 0).
    pub fn expand<const D: usize>(&self, solution: &Mat<f64>) -> Vec<Point<D>> {
        self.reduced
            .iter()
            .map(|slot| {
                slot.map_or(Point::<D>::zeros(), |k| {
                    Point::<D>::from_fn(|comp, _| solution[(D * k + comp, 0)])
                })
            })
            .collect()
    }
}

/// The lengths of the inputs against `n` nodes and the pairs of `neighbours`, and the
/// per-node `extra` arrays (name, length) against `n`.
pub(super) fn check_lengths<const D: usize>(
    n: usize,
    neighbours: &Neighbours,
    w: &[f64],
    matrix_volumes: &[SMatrix<f64, D, D>],
    gradient: &Gradient<D>,
    extra: &[(&'static str, usize)],
) -> Result<(), CorrectionError> {
    let pairs = neighbours.pair_count();
    let per_pair = [
        ("kernel values", w.len(), pairs),
        ("gradient", gradient.coefficients.len(), pairs),
    ];
    let per_node = [
        ("matrix volumes", matrix_volumes.len()),
        ("neighbours", neighbours.node_count()),
    ];
    let per_node = per_node
        .iter()
        .chain(extra)
        .map(|&(what, len)| (what, len, n));
    for (what, len, expected) in per_node.chain(per_pair) {
        if len != expected {
            return Err(CorrectionError::LengthMismatch {
                what,
                len,
                expected,
            });
        }
    }
    Ok(())
}

/// Every `M_i` invertible with `κ_F(M_i) ≤ MAX_MATRIX_VOLUME_CONDITION` (lowest failing node).
pub(super) fn check_matrix_volumes<const D: usize>(
    matrix_volumes: &[SMatrix<f64, D, D>],
) -> Result<(), CorrectionError> {
    for (node, m) in matrix_volumes.iter().enumerate() {
        let condition = m
            .try_inverse()
            .map_or(f64::INFINITY, |inv| m.norm() * inv.norm());
        if !(condition.is_finite() && condition <= MAX_MATRIX_VOLUME_CONDITION) {
            return Err(CorrectionError::SingularMatrixVolume { node, condition });
        }
    }
    Ok(())
}

/// Lower-triangle triplets of node `i`'s block `(R_iᵀ diag(W) R_i) ⊗ (M_i M_iᵀ)`.
fn local_triplets<const D: usize>(
    i: usize,
    points: &[Point<D>],
    neighbours: &Neighbours,
    w: &[f64],
    matrix_volumes: &[SMatrix<f64, D, D>],
    gradient: &Gradient<D>,
    reduced: &[Option<usize>],
) -> Vec<Triplet<usize, usize, f64>> {
    let r = local_residual_matrix(i, points, neighbours, gradient);
    let row = neighbours.neighbours(i);
    let start = neighbours.offsets()[i];
    let mut wr = r.clone();
    for (p, wp) in w[start..start + row.len()].iter().enumerate() {
        wr.row_mut(p).scale_mut(*wp);
    }
    let k = r.transpose() * wr;
    let p = matrix_volumes[i] * matrix_volumes[i].transpose();
    let global = |q: usize| if q == 0 { i } else { row[q - 1] as usize };
    let m = row.len() + 1;
    let mut out = Vec::with_capacity(m * m * D * D / 2 + m * D);
    for q in 0..m {
        let Some(gq) = reduced[global(q)] else {
            continue;
        };
        for s in 0..m {
            let Some(gs) = reduced[global(s)] else {
                continue;
            };
            for c1 in 0..D {
                let col = D * gq + c1;
                for c2 in 0..D {
                    let row_index = D * gs + c2;
                    if row_index >= col {
                        out.push(Triplet::new(row_index, col, k[(s, q)] * p[(c2, c1)]));
                    }
                }
            }
        }
    }
    out
}

/// Corrects a linearly consistent `gradient` so that the embedded defects vanish,
/// `C̃_j = Σ_i M_i Ã_ij − G_j = 0`: `c` holds the uncorrected `C_j` of
/// [`embedded_compatibility_vectors`], `w` the `W_ij`, `matrix_volumes` the `M_i`. The cloud
/// may hold several bodies; the geometric precondition must hold at the boundary points of each
/// (see [`BoundaryPoints::fixed`](crate::embedded::BoundaryPoints::fixed)).
///
/// # Errors
/// As [`EmbeddedCompatibilityMatrix::assemble`], and [`CorrectionError::Factorisation`].
///
/// [`embedded_compatibility_vectors`]: crate::embedded::embedded_compatibility_vectors
pub fn correct_exact_embedded<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    w: &[f64],
    matrix_volumes: &[SMatrix<f64, D, D>],
    gradient: &Gradient<D>,
    c: &[Point<D>],
) -> Result<Correction<D>, CorrectionError> {
    let extra = [("compatibility vectors", c.len())];
    check_lengths(
        points.len(),
        neighbours,
        w,
        matrix_volumes,
        gradient,
        &extra,
    )?;
    let s = EmbeddedCompatibilityMatrix::assemble(points, neighbours, w, matrix_volumes, gradient)?;
    let matrix_nonzeros = s.lower.compute_nnz();
    let llt = s
        .lower
        .sp_cholesky(Side::Lower)
        .map_err(|e| CorrectionError::Factorisation(format!("{e:?}")))?;
    let solution = llt.solve(&s.right_hand_side(c));
    let multipliers = s.expand::<D>(&solution);
    let gradient = embedded_corrected_coefficients(
        points,
        neighbours,
        w,
        matrix_volumes,
        gradient,
        &multipliers,
    );
    Ok(Correction::exact(gradient, multipliers, matrix_nonzeros))
}

/// `ã_ik = (I − Λ_i) a_ik + λ_ik`, `λ_ij = W_ij M_iᵀ r_ij(μ)`, `Λ_i = Σ_j λ_ij ⊗ (x_j − x_i)`,
/// `r_ij(μ) = μ_j − μ_i − (∇_i μ)(x_j − x_i)` with `(∇_i μ)_{c·} = ∇_i μ^c` (row per component).
/// Rows in parallel, each node writing its own: parallel equals serial.
///
/// # Panics
/// If the lengths do not match `neighbours`.
pub fn embedded_corrected_coefficients<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    w: &[f64],
    matrix_volumes: &[SMatrix<f64, D, D>],
    gradient: &Gradient<D>,
    multipliers: &[Point<D>],
) -> Gradient<D> {
    let rows: Vec<Vec<Point<D>>> = (0..points.len())
        .into_par_iter()
        .map(|i| {
            let row = neighbours.neighbours(i);
            let start = neighbours.offsets()[i];
            let a = &gradient.coefficients[start..start + row.len()];
            // (∇_i μ) = Σ_j (μ_j − μ_i) ⊗ a_ij: row c is ∇_i μ^c.
            let grad_mu = row
                .iter()
                .zip(a)
                .fold(SMatrix::<f64, D, D>::zeros(), |g, (&j, aj)| {
                    g + (multipliers[j as usize] - multipliers[i]) * aj.transpose()
                });
            let mt = matrix_volumes[i].transpose();
            let lambda: Vec<Point<D>> = row
                .iter()
                .enumerate()
                .map(|(p, &j)| {
                    let j = j as usize;
                    let d = points[j] - points[i];
                    let r = multipliers[j] - multipliers[i] - grad_mu * d;
                    mt * r * w[start + p]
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
