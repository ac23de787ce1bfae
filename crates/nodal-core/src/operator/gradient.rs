//! [`Gradient`]: a sparse gradient operator in difference form.

use rayon::prelude::*;

use crate::neighbours::Neighbours;
use crate::Point;

/// A gradient `∇_i u = Σ_{j ∈ N(i)} a_ij (u_j − u_i)` with one coefficient `a_ij ∈ R^D` per
/// directed pair of `neighbours` (same CSR order).
#[derive(Clone, Debug, PartialEq)]
pub struct Gradient<const D: usize> {
    /// `a_ij` per directed pair.
    pub coefficients: Vec<Point<D>>,
}

impl<const D: usize> Gradient<D> {
    /// `∇_i u` for every node (one gather per node: parallel equals serial).
    pub fn apply(&self, neighbours: &Neighbours, u: &[f64]) -> Vec<Point<D>> {
        (0..neighbours.node_count())
            .into_par_iter()
            .map(|i| self.apply_at(neighbours, u, i))
            .collect()
    }

    /// `∇_i u` at node `i`.
    pub fn apply_at(&self, neighbours: &Neighbours, u: &[f64], i: usize) -> Point<D> {
        let start = neighbours.offsets()[i];
        neighbours
            .neighbours(i)
            .iter()
            .zip(&self.coefficients[start..])
            .fold(Point::<D>::zeros(), |acc, (&j, a)| {
                acc + a * (u[j as usize] - u[i])
            })
    }

    /// The diagonal coefficient `A_ii = −Σ_j a_ij`.
    pub fn diagonal(&self, neighbours: &Neighbours, i: usize) -> Point<D> {
        let range = neighbours.offsets()[i]..neighbours.offsets()[i + 1];
        -self.coefficients[range].iter().sum::<Point<D>>()
    }

    /// Linear-consistency error per node, `‖Σ_j a_ij ⊗ (x_j − x_i) − I‖_F` (0 for an operator
    /// exact on linear fields).
    pub fn consistency_errors(&self, neighbours: &Neighbours, points: &[Point<D>]) -> Vec<f64> {
        (0..neighbours.node_count())
            .into_par_iter()
            .map(|i| {
                let start = neighbours.offsets()[i];
                let moment = neighbours
                    .neighbours(i)
                    .iter()
                    .zip(&self.coefficients[start..])
                    .fold(nalgebra::SMatrix::<f64, D, D>::zeros(), |m, (&j, a)| {
                        m + a * (points[j as usize] - points[i]).transpose()
                    });
                (moment - nalgebra::SMatrix::<f64, D, D>::identity()).norm()
            })
            .collect()
    }

    /// The largest of the [`consistency_errors`](Self::consistency_errors) (0 for an empty
    /// cloud; NaN propagates, so a NaN coefficient is never reported as consistent).
    pub fn max_consistency_error(&self, neighbours: &Neighbours, points: &[Point<D>]) -> f64 {
        self.consistency_errors(neighbours, points)
            .into_iter()
            .fold(0.0, |m, e| {
                if e.is_nan() || m.is_nan() {
                    f64::NAN
                } else {
                    m.max(e)
                }
            })
    }
}
