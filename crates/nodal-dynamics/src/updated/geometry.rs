//! The deformation of the cloud itself, measured with the stencils of the reference
//! configuration: `F^geo_i = Σ_j (x_j − x_i) ⊗ a⁰_ij`, with `a⁰` the gradient the formulation
//! builds on the reference positions (linearly consistent with RSPH1, so `F^geo = F` for every
//! affine motion). The integrated `F_i` of the updated Lagrangian should stay close to it; when
//! it does not, the stresses belong to a deformation the cloud does not have.

use rayon::prelude::*;

use nodal_core::neighbours::Neighbours;
use nodal_core::Point;

use crate::tensor::determinant;
use crate::Tensor;

/// The reference pairs and the reference gradient `a⁰_ij` on them.
#[derive(Clone, Debug)]
pub(super) struct ReferenceStencils<const D: usize> {
    pairs: Neighbours,
    gradient: Vec<Point<D>>,
}

impl<const D: usize> ReferenceStencils<D> {
    /// The stencils `pairs` with the gradient rows `a⁰` of the reference configuration.
    pub fn new(pairs: Neighbours, gradient: Vec<Point<D>>) -> Self {
        Self { pairs, gradient }
    }

    /// The pairs of the reference configuration (those of the hourglass control too).
    pub fn pairs(&self) -> &Neighbours {
        &self.pairs
    }

    /// `F^geo_i = Σ_j (x_j − x_i) ⊗ a⁰_ij` at positions `x`.
    pub fn deformation(&self, i: usize, x: &[Point<D>]) -> Tensor<D> {
        let range = self.pairs.offsets()[i]..self.pairs.offsets()[i + 1];
        self.pairs
            .neighbours(i)
            .iter()
            .zip(&self.gradient[range])
            .fold(Tensor::<D>::zeros(), |f, (&j, a)| {
                f + (x[j as usize] - x[i]) * a.transpose()
            })
    }

    /// `max_i |J_i / J^geo_i − 1|`: how far the volume change of the integrated `F_i` is from
    /// that of the cloud at positions `x` (infinite where the cloud has inverted a stencil).
    pub fn volume_mismatch(&self, x: &[Point<D>], deformation: &[Tensor<D>]) -> f64 {
        deformation
            .par_iter()
            .enumerate()
            .map(|(i, f)| {
                let geometric = determinant(&self.deformation(i, x));
                if geometric > 0.0 {
                    (determinant(f) / geometric - 1.0).abs()
                } else {
                    f64::INFINITY
                }
            })
            .reduce(|| 0.0, f64::max)
    }
}
