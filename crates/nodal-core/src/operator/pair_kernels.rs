//! Kernel values cached once per neighbour update (one entry per directed pair).

use rayon::prelude::*;

use crate::kernel::Kernel;
use crate::neighbours::Neighbours;
use crate::Point;

/// `W_ij` and `∇W_ij = ∇_{x_i} W(|x_i − x_j|)` for every directed pair `k = (i, j)` of a stencil
/// set, in CSR order, plus `W(0)` for the self term. Operators read these; they never re-evaluate
/// the kernel.
#[derive(Clone, Debug, PartialEq)]
pub struct PairKernels<const D: usize> {
    /// `W_ij` per pair.
    pub value: Vec<f64>,
    /// `∇W_ij` per pair.
    pub gradient: Vec<Point<D>>,
    /// `W(0)`.
    pub self_value: f64,
}

impl<const D: usize> PairKernels<D> {
    /// Evaluates `kernel` on every pair of `neighbours` (parallel; identical to serial).
    pub fn new(points: &[Point<D>], neighbours: &Neighbours, kernel: &Kernel<D>) -> Self {
        let rows: Vec<(Vec<f64>, Vec<Point<D>>)> = (0..neighbours.node_count())
            .into_par_iter()
            .map(|i| {
                neighbours
                    .neighbours(i)
                    .iter()
                    .map(|&j| kernel.value_and_gradient(&(points[i] - points[j as usize])))
                    .unzip()
            })
            .collect();
        let mut value = Vec::with_capacity(neighbours.pair_count());
        let mut gradient = Vec::with_capacity(neighbours.pair_count());
        for (v, g) in rows {
            value.extend(v);
            gradient.extend(g);
        }
        Self {
            value,
            gradient,
            self_value: kernel.value(0.0),
        }
    }
}
