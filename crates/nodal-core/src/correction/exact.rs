//! The exact compatibility correction (Pierrot & Fougeron 2015; `docs/theory.md` §3–4), on fitted
//! and embedded clouds.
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
//! **Embedded clouds** (boundary points, Fougeron & Aubry, CMAME 343, 2019; `docs/theory.md` §4).
//! The defect of `∇̃` is `C̃ = C + Σ_i M_i Σ_j λ_ij r_ij(·)` with the matrix volumes `M_i`; the
//! least change is `λ_ij = W_ij M_iᵀ r_ij(μ)`, `r_ij(μ) = (r_ij(μ^c))_c ∈ R^D`, and the
//! multipliers solve one `DN × DN` system `S μ = −C`,
//! `S = Σ_i (R_iᵀ diag_j(W_ij) R_i) ⊗ (M_i M_iᵀ)` (dof `(j, c)` numbered `D j + c`), which couples
//! the components; for `M_i = V_i I` it splits into the `D` fitted systems. When every `M_i` is
//! invertible its null space is the fields affine in each component on each body, `−C` is
//! orthogonal to it iff the embedded geometric precondition holds on every body
//! (`Σ_{j∈B_k} C_j = −Σ_{b∈B_k} Γ_b`, `Σ_{j∈B_k} C_j ⊗ x_j = V_k I − Σ_{b∈B_k} Γ_b ⊗ x_b`, `b ∈ B_k`
//! when `i(b) ∈ B_k`, `V_k = Σ_{i∈B_k} V_i`), and all `D` components of the same `D + 1` nodes
//! per body are pinned. Both cases are one assembly with the node metric `P_i` (`V_i² I` or
//! `M_i M_iᵀ`, [`NodeMetric`]).
//!
//! In difference form the corrected coefficients are `ã_ik = (I − Λ_i) a_ik + λ_ik` with
//! `Λ_i = Σ_j λ_ij ⊗ (x_j − x_i)`: linear consistency is kept,
//! `Σ_k ã_ik ⊗ (x_k − x_i) = (I − Λ_i) I + Λ_i = I`, and zero order by the difference form.
//!
//! [`Bodies`]: crate::neighbours::Bodies

use faer::sparse::{SparseColMat, Triplet};
use faer::Mat;
use nalgebra::{DMatrix, SMatrix};
use rayon::prelude::*;

use super::metric::{MatrixVolumeProducts, NodeMetric, SquaredVolumes};
use super::{Correction, CorrectionError, CorrectionInput};
use crate::cholesky::SymbolicCholesky;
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

/// The reduced compatibility matrix: `S` with the rows and columns of the pinned nodes (all their
/// dofs) removed (lower triangle, faer CSC), which is symmetric positive definite. A fitted
/// cloud has one dof per node and `D` right-hand sides; an embedded cloud `D` dofs per node
/// (dof `(j, c)` at `D · reduced[j] + c`) and one right-hand side.
#[derive(Clone, Debug)]
pub struct CompatibilityMatrix {
    /// Lower triangle of the reduced `S`.
    pub lower: SparseColMat<usize, f64>,
    /// Reduced index of each node, `None` for a pinned node.
    pub reduced: Vec<Option<usize>>,
    /// Unknowns per node: 1 (fitted, the components decouple) or `D` (embedded).
    pub dofs_per_node: usize,
}

impl CompatibilityMatrix {
    /// Assembles `S = Σ_i (R_iᵀ diag_j(W_ij) R_i) ⊗ P_i` from the local matrices `R_i`, node by
    /// node in parallel (faer sums the duplicates), with `P_i = V_i²` (fitted) or `M_i M_iᵀ`
    /// (embedded).
    ///
    /// # Errors
    /// As [`CorrectionInput`]'s checks ([`CorrectionError`]), and
    /// [`CorrectionError::Factorisation`] if the triplets do not form a matrix.
    pub fn assemble<const D: usize>(
        input: &CorrectionInput<'_, D>,
    ) -> Result<Self, CorrectionError> {
        match input.matrix_volumes {
            None => Self::assemble_with(input, &SquaredVolumes(input.volumes)),
            Some(m) => Self::assemble_with(input, &MatrixVolumeProducts::new(m)),
        }
    }

    fn assemble_with<const D: usize, P: NodeMetric<D>>(
        input: &CorrectionInput<'_, D>,
        metric: &P,
    ) -> Result<Self, CorrectionError> {
        let reduced = input.reduced_numbering()?;
        let dofs_per_node = if P::COUPLED { D } else { 1 };
        let size = reduced.iter().flatten().count() * dofs_per_node;
        let triplets: Vec<Triplet<usize, usize, f64>> = (0..input.points.len())
            .into_par_iter()
            .flat_map_iter(|i| local_triplets(i, input, metric, &reduced))
            .collect();
        let lower = SparseColMat::<usize, f64>::try_new_from_triplets(size, size, &triplets)
            .map_err(|e| CorrectionError::Factorisation(format!("{e:?}")))?;
        Ok(Self {
            lower,
            reduced,
            dofs_per_node,
        })
    }

    /// The reduced row and the column of component `comp` of node slot `k`.
    fn dof(&self, k: usize, comp: usize) -> (usize, usize) {
        let dofs = self.dofs_per_node;
        (dofs * k + comp % dofs, comp / dofs)
    }

    /// The right-hand sides `−C` on the reduced numbering: `D` columns (fitted) or one
    /// (embedded).
    pub fn right_hand_sides<const D: usize>(&self, c: &[Point<D>]) -> Mat<f64> {
        let mut rhs = Mat::<f64>::zeros(self.lower.nrows(), D / self.dofs_per_node);
        for (cj, slot) in c.iter().zip(&self.reduced) {
            if let Some(k) = slot {
                for comp in 0..D {
                    rhs[self.dof(*k, comp)] = -cj[comp];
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
                    Point::<D>::from_fn(|comp, _| solution[self.dof(k, comp)])
                })
            })
            .collect()
    }
}

/// Lower-triangle triplets of node `i`'s block `(R_iᵀ diag(W) R_i) ⊗ P_i` on the reduced
/// numbering (`P_i` scalar when the metric does not couple the components).
fn local_triplets<const D: usize, P: NodeMetric<D>>(
    i: usize,
    input: &CorrectionInput<'_, D>,
    metric: &P,
    reduced: &[Option<usize>],
) -> Vec<Triplet<usize, usize, f64>> {
    let r = local_residual_matrix(i, input.points, input.neighbours, input.gradient);
    let row = input.neighbours.neighbours(i);
    let start = input.neighbours.offsets()[i];
    let scale = metric.block_scale(i);
    let mut wr = r.clone();
    for (p, wp) in input.w[start..start + row.len()].iter().enumerate() {
        wr.row_mut(p).scale_mut(*wp * scale);
    }
    let k = r.transpose() * wr;
    let coupling = metric.coupling(i);
    let dofs = if P::COUPLED { D } else { 1 };
    let value = |s: usize, q: usize, c2: usize, c1: usize| {
        if P::COUPLED {
            k[(s, q)] * coupling[(c2, c1)]
        } else {
            k[(s, q)]
        }
    };
    let global = |q: usize| if q == 0 { i } else { row[q - 1] as usize };
    let m = row.len() + 1;
    let mut out = Vec::with_capacity((m * dofs) * (m * dofs + 1) / 2);
    for q in 0..m {
        let Some(gq) = reduced[global(q)] else {
            continue;
        };
        for s in 0..m {
            let Some(gs) = reduced[global(s)] else {
                continue;
            };
            for c1 in 0..dofs {
                let col = dofs * gq + c1;
                for c2 in 0..dofs {
                    let row_index = dofs * gs + c2;
                    if row_index >= col {
                        out.push(Triplet::new(row_index, col, value(s, q, c2, c1)));
                    }
                }
            }
        }
    }
    out
}

/// Corrects a linearly consistent gradient so that its defects vanish: `C̃_j = Σ_i V_i Ã_ij − Γ_j
/// = 0` on a fitted cloud, `C̃_j = Σ_i M_i Ã_ij − G_j = 0` on an embedded one. The cloud may hold
/// several bodies (module notes); the geometric precondition must hold on each of them for the
/// result to be compatible (otherwise the residual `C̃` is what remains orthogonal to the
/// pinning; for boundary points see
/// [`BoundaryPoints::fixed`](crate::embedded::BoundaryPoints::fixed)).
/// The Cholesky factor of `S` is analysed first and refused if it needs more than
/// `factor_memory` bytes (`None`: no limit).
///
/// # Errors
/// As [`CompatibilityMatrix::assemble`], [`CorrectionError::FactorTooLarge`] and
/// [`CorrectionError::Factorisation`].
pub fn correct_exact<const D: usize>(
    input: &CorrectionInput<'_, D>,
    factor_memory: Option<u64>,
) -> Result<Correction<D>, CorrectionError> {
    let s = CompatibilityMatrix::assemble(input)?;
    let matrix_nonzeros = s.lower.compute_nnz();
    let symbolic =
        SymbolicCholesky::analyse(s.lower.as_ref()).map_err(CorrectionError::Factorisation)?;
    symbolic.check_memory(factor_memory)?;
    let llt = symbolic
        .factorise(s.lower.as_ref())
        .map_err(CorrectionError::Factorisation)?;
    let solution = llt.solve(s.right_hand_sides(input.c));
    let multipliers = s.expand::<D>(&solution);
    let gradient = corrected_coefficients(input, &multipliers);
    Ok(Correction::exact(gradient, multipliers, matrix_nonzeros))
}

/// `ã_ik = (I − Λ_i) a_ik + λ_ik`, `λ_ij = W_ij H_iᵀ r_ij(μ)` (`H_i = V_i I` fitted, `M_i`
/// embedded), `Λ_i = Σ_j λ_ij ⊗ (x_j − x_i)`, `r_ij(μ) = μ_j − μ_i − (∇_i μ)(x_j − x_i)` with
/// `(∇_i μ)_{c·} = ∇_i μ^c` (row per component), for any multipliers `μ`. Rows in parallel, each
/// node writing its own: parallel equals serial.
///
/// # Panics
/// If the lengths do not match `neighbours`.
pub fn corrected_coefficients<const D: usize>(
    input: &CorrectionInput<'_, D>,
    multipliers: &[Point<D>],
) -> Gradient<D> {
    match input.matrix_volumes {
        None => corrected_with(input, &SquaredVolumes(input.volumes), multipliers),
        Some(m) => corrected_with(input, &MatrixVolumeProducts::new(m), multipliers),
    }
}

fn corrected_with<const D: usize, P: NodeMetric<D>>(
    input: &CorrectionInput<'_, D>,
    metric: &P,
    multipliers: &[Point<D>],
) -> Gradient<D> {
    let (points, neighbours, gradient) = (input.points, input.neighbours, input.gradient);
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
            let lambda: Vec<Point<D>> = row
                .iter()
                .enumerate()
                .map(|(p, &j)| {
                    let j = j as usize;
                    let d = points[j] - points[i];
                    let r = multipliers[j] - multipliers[i] - grad_mu * d;
                    metric.lambda(i, input.w[start + p], r)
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
