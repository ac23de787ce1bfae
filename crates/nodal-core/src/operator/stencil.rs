//! [`Stencil`]: the per-node input shared by the row rules of [`build_gradient`](super::build_gradient).

use nalgebra::SMatrix;

use super::OperatorError;
use crate::kernel::{conditioned_inverse, PairKernels};
use crate::neighbours::Neighbours;
use crate::Point;

/// Everything a row rule reads at node `i = node`: positions, volumes, the stencil `N(i)` and
/// the cached `W_ij`, `∇W_ij` of its pairs (in the order of `neighbours`).
#[derive(Clone, Copy, Debug)]
pub struct Stencil<'a, const D: usize> {
    /// The node `i`.
    pub node: usize,
    /// All node positions `x_k`.
    pub points: &'a [Point<D>],
    /// All nodal volumes `V_k`.
    pub volumes: &'a [f64],
    /// `N(i)`, ascending, self excluded.
    pub neighbours: &'a [u32],
    /// `W_ij` for `j ∈ N(i)`.
    pub value: &'a [f64],
    /// `∇W_ij = ∇_{x_i} W(|x_i − x_j|)` for `j ∈ N(i)`.
    pub gradient: &'a [Point<D>],
    /// `W(0)`, the self term.
    pub self_value: f64,
}

impl<'a, const D: usize> Stencil<'a, D> {
    /// The stencil of node `i`.
    ///
    /// # Panics
    /// If `i` is not a node of `neighbours` or the arrays are shorter than the stencils need
    /// ([`build_gradient`](super::build_gradient) checks the lengths first).
    pub fn new(
        i: usize,
        points: &'a [Point<D>],
        neighbours: &'a Neighbours,
        kernels: &'a PairKernels<D>,
        volumes: &'a [f64],
    ) -> Self {
        let range = neighbours.offsets()[i]..neighbours.offsets()[i + 1];
        Self {
            node: i,
            points,
            volumes,
            neighbours: neighbours.neighbours(i),
            value: &kernels.value[range.clone()],
            gradient: &kernels.gradient[range],
            self_value: kernels.self_value[i],
        }
    }

    /// `(j, x_j − x_i, V_j, W_ij, ∇W_ij)` for every `j ∈ N(i)`, in stencil order.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, Point<D>, f64, f64, Point<D>)> + '_ {
        let xi = self.points[self.node];
        self.neighbours
            .iter()
            .zip(self.value)
            .zip(self.gradient)
            .map(move |((&j, &w), &dw)| {
                let j = j as usize;
                (j, self.points[j] - xi, self.volumes[j], w, dw)
            })
    }

    /// `M⁻¹`, or [`OperatorError::SingularMoment`] at this node if `M` is not invertible or
    /// `κ_F(M) > MAX_MOMENT_CONDITION`.
    pub fn checked_inverse(
        &self,
        m: SMatrix<f64, D, D>,
    ) -> Result<SMatrix<f64, D, D>, OperatorError> {
        conditioned_inverse(&m).map_err(|condition| OperatorError::SingularMoment {
            node: self.node,
            condition,
        })
    }
}
