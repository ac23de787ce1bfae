//! The compatibility matrix `S` applied without assembling it.
//!
//! `S = Σ_i (R_iᵀ diag_j(W_ij) R_i) ⊗ P_i` with a symmetric positive `D × D` metric per node:
//! `P_i = V_i² I` on fitted clouds (the `D` components decouple into equal systems) and
//! `P_i = M_i M_iᵀ` with the matrix volumes of embedded clouds (`docs/theory.md` §4; the components
//! couple). With `d_ij = x_j − x_i`, `G_i = ∇_i μ` (one column per component) and the weighted
//! residuals `ρ_ij = W_ij P_i r_ij(μ) = W_ij P_i (μ_j − μ_i − G_iᵀ d_ij)`, the product reads,
//! since the coefficient of `u_j` in `r_ik(u)` is `δ_kj − δ_ij − A_ij·d_ik`,
//!
//! `(S μ)_j = Σ_{i∈N(j)} ρ_ij − σ_j − Σ_i Λ_iᵀ A_ij`, `σ_i = Σ_k ρ_ik`, `Λ_i = Σ_k d_ik ⊗ ρ_ik`.
//!
//! Two gathers over the pairs (`O(|pairs| D²)` per product, against `O(|2-ring| D)` for an
//! assembled `S`, and no assembly): each node writes only its own output, so the product is
//! bitwise independent of the thread count. The second gather reads, for node `j`, the `W_ij`
//! and `a_ij` of the pairs `(i, j)` that end at `j`; they are copied once into row `j`'s order
//! (`incoming_weights`, `incoming_gradient`) so that it streams them instead of fetching each
//! from another row (a cache miss per pair on large clouds).

use nalgebra::SMatrix;
use rayon::prelude::*;

use super::super::metric::NodeMetric;
use super::super::CorrectionInput;
use crate::neighbours::Neighbours;
use crate::operator::{reverse_pairs, Gradient};
use crate::Point;

/// The compatibility matrix `S` with the node metric `P`, matrix-free.
pub(crate) struct CompatibilityOperator<'a, const D: usize, P> {
    pub(super) points: &'a [Point<D>],
    pub(super) neighbours: &'a Neighbours,
    pub(super) w: &'a [f64],
    /// The `V_i` of the stopping norm `Σ_j |C̃_j|² / V_j`.
    pub(super) volumes: &'a [f64],
    pub(super) metric: P,
    pub(super) gradient: &'a Gradient<D>,
    /// `W_ij` at the slot of pair `(j, i)`: the weights of the pairs ending at `j`, in row `j`.
    incoming_weights: Vec<f64>,
    /// `a_ij` at the slot of pair `(j, i)`.
    incoming_gradient: Vec<Point<D>>,
}

/// Per-node quantities of one product: `G_i = ∇_i μ`, `σ_i`, `Λ_i`.
type NodeTerms<const D: usize> = (SMatrix<f64, D, D>, Point<D>, SMatrix<f64, D, D>);

impl<'a, const D: usize, P: NodeMetric<D>> CompatibilityOperator<'a, D, P> {
    /// `S` of `input` with the node metric `metric`.
    pub(crate) fn new(input: &CorrectionInput<'a, D>, metric: P) -> Self {
        let reverse = reverse_pairs(input.neighbours);
        let coefficients = &input.gradient.coefficients;
        Self {
            points: input.points,
            neighbours: input.neighbours,
            w: input.w,
            volumes: input.volumes,
            metric,
            gradient: input.gradient,
            incoming_weights: reverse.par_iter().map(|&k| input.w[k]).collect(),
            incoming_gradient: reverse.par_iter().map(|&k| coefficients[k]).collect(),
        }
    }

    /// The pair range of node `i`.
    fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.neighbours.offsets()[i]..self.neighbours.offsets()[i + 1]
    }

    /// The pairs `(i, j)` that end at `j`: each neighbour `i ∈ N(j)` with `W_ij` and `a_ij`.
    fn incoming(&self, j: usize) -> impl Iterator<Item = (usize, f64, &Point<D>)> + '_ {
        let range = self.range(j);
        self.neighbours
            .neighbours(j)
            .iter()
            .zip(&self.incoming_weights[range.clone()])
            .zip(&self.incoming_gradient[range])
            .map(|((&i, &w), a)| (i as usize, w, a))
    }

    /// `G_i = Σ_k a_ik ⊗ (μ_k − μ_i)` (column `c` is `∇_i μ^c`).
    fn gradient_at(&self, mu: &[Point<D>], i: usize) -> SMatrix<f64, D, D> {
        let range = self.range(i);
        self.neighbours
            .neighbours(i)
            .iter()
            .zip(&self.gradient.coefficients[range])
            .fold(SMatrix::zeros(), |g, (&k, a)| {
                g + a * (mu[k as usize] - mu[i]).transpose()
            })
    }

    /// `ρ_ij = W_ij P_i (μ_j − μ_i − G_iᵀ d_ij)` for the pair `(i, j)` of weight `w_ij`.
    fn rho(
        &self,
        mu: &[Point<D>],
        g_i: &SMatrix<f64, D, D>,
        i: usize,
        j: usize,
        w_ij: f64,
    ) -> Point<D> {
        let d = self.points[j] - self.points[i];
        self.metric
            .weighted(i, w_ij, mu[j] - mu[i] - g_i.transpose() * d)
    }

    fn node_terms(&self, mu: &[Point<D>], i: usize) -> NodeTerms<D> {
        let g = self.gradient_at(mu, i);
        let weights = &self.w[self.range(i)];
        let (sigma, lambda) = self.neighbours.neighbours(i).iter().zip(weights).fold(
            (Point::<D>::zeros(), SMatrix::<f64, D, D>::zeros()),
            |(s, l), (&k, &w)| {
                let k = k as usize;
                let rho = self.rho(mu, &g, i, k, w);
                (
                    s + rho,
                    l + (self.points[k] - self.points[i]) * rho.transpose(),
                )
            },
        );
        (g, sigma, lambda)
    }

    /// `S μ` on every node (pinned nodes included: their rows complete the defect `C + S μ`).
    pub(crate) fn apply(&self, mu: &[Point<D>]) -> Vec<Point<D>> {
        let n = self.neighbours.node_count();
        let terms: Vec<NodeTerms<D>> = (0..n)
            .into_par_iter()
            .map(|i| self.node_terms(mu, i))
            .collect();
        (0..n)
            .into_par_iter()
            .map(|j| {
                let (_, sigma_j, lambda_j) = &terms[j];
                let a_jj = self.gradient.diagonal(self.neighbours, j);
                let own = -sigma_j - lambda_j.transpose() * a_jj;
                self.incoming(j).fold(own, |acc, (i, w, a)| {
                    let (g_i, _, lambda_i) = &terms[i];
                    acc + self.rho(mu, g_i, i, j, w) - lambda_i.transpose() * a
                })
            })
            .collect()
    }

    /// The diagonal `S_(jc)(jc) = Σ_i (P_i)_cc Σ_k W_ik (R_i)_kj²`: with
    /// `Q_i = Σ_k W_ik d_ik ⊗ d_ik`, `m_i = Σ_k W_ik d_ik`, `ω_i = Σ_k W_ik`, the own term is
    /// `diag(P_j) (ω_j + 2 A_jj·m_j + A_jjᵀ Q_j A_jj)` and node `i ∈ N(j)` adds
    /// `diag(P_i) (a_ijᵀ Q_i a_ij − 2 W_ij a_ij·d_ij + W_ij)`.
    pub(crate) fn diagonal(&self) -> Vec<Point<D>> {
        let n = self.neighbours.node_count();
        let moments: Vec<(f64, Point<D>, SMatrix<f64, D, D>)> = (0..n)
            .into_par_iter()
            .map(|i| {
                let range = self.range(i);
                self.neighbours
                    .neighbours(i)
                    .iter()
                    .zip(&self.w[range])
                    .fold(
                        (0.0, Point::<D>::zeros(), SMatrix::<f64, D, D>::zeros()),
                        |(o, m, big), (&k, &wk)| {
                            let d = self.points[k as usize] - self.points[i];
                            (o + wk, m + d * wk, big + d * d.transpose() * wk)
                        },
                    )
            })
            .collect();
        (0..n)
            .into_par_iter()
            .map(|j| {
                let (omega, m, big) = &moments[j];
                let a_jj = self.gradient.diagonal(self.neighbours, j);
                let own = self.metric.diagonal(j)
                    * (omega + 2.0 * a_jj.dot(m) + (a_jj.transpose() * big * a_jj)[0]);
                self.incoming(j).fold(own, |acc, (i, wk, a)| {
                    let d = self.points[j] - self.points[i];
                    let big_i = &moments[i].2;
                    acc + self.metric.diagonal(i)
                        * ((a.transpose() * big_i * a)[0] - 2.0 * wk * a.dot(&d) + wk)
                })
            })
            .collect()
    }
}
