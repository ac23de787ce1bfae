//! [`VolumeDerivatives`]: `∂V_i/∂x_j` of volumes that are functions of the cloud, and the
//! Shepard case.

use rayon::prelude::*;

use crate::kernel::PairKernels;
use crate::neighbours::Neighbours;
use crate::Point;

/// The derivatives of nodal volumes `V_i(x_1, …, x_N, Ω)` with respect to the node positions,
/// on a stencil set: `∂V_i/∂x_i` per node and `∂V_i/∂x_j` per directed pair `(i, j)` (CSR order
/// of the [`Neighbours`] they were built on). Pairs outside the stencils have zero derivative.
///
/// With them the volumes alone define the operators (`docs/theory.md` §5): the dual gradient
/// `V_j (∇*f)_j = −Σ_i f_i ∂V_i/∂x_j` ([`dual_gradient`](crate::operator::volume_gradient)), and
/// the primal divergence `V_i (∇·v)_i = Σ_j ∂V_i/∂x_j·v_j + B_i·v̄` when Ω follows the nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeDerivatives<const D: usize> {
    /// `∂V_i/∂x_i` per node.
    pub diagonal: Vec<Point<D>>,
    /// `∂V_i/∂x_j` per directed pair `(i, j)`.
    pub pairs: Vec<Point<D>>,
}

impl<const D: usize> VolumeDerivatives<D> {
    /// `Σ_j ∂V_i/∂x_j` over every node `j` (self included): the rate of change of `V_i` when the
    /// whole cloud translates and Ω stays. Translation invariance,
    /// `V_i(x + a, Ω + a) = V_i(x, Ω)`, makes it `−B_i` with `B_i·a` the rate of change of `V_i`
    /// when Ω alone translates by `a` — the domain (boundary) term of `docs/theory.md` §5. It is zero
    /// for every node whose volume does not see Ω (interior Voronoi cells, all Shepard volumes).
    pub fn translation_rate(&self, neighbours: &Neighbours, i: usize) -> Point<D> {
        let range = neighbours.offsets()[i]..neighbours.offsets()[i + 1];
        self.pairs[range]
            .iter()
            .fold(self.diagonal[i], |sum, d| sum + d)
    }

    /// `∂V_tot/∂x_j = Σ_i ∂V_i/∂x_j` for every node `j` (a gather over the reverse pairs of a
    /// symmetric stencil set, `reverse[(j, i)] = (i, j)`): the uniform-pressure force
    /// `P_u ∂V_tot/∂x_j` per unit pressure (`docs/theory.md` §6), zero for volumes that sum to a
    /// constant (Voronoi, partition of unity).
    pub fn total_volume_gradient(
        &self,
        neighbours: &Neighbours,
        reverse: &[usize],
    ) -> Vec<Point<D>> {
        let offsets = neighbours.offsets();
        (0..neighbours.node_count())
            .into_par_iter()
            .map(|j| {
                (offsets[j]..offsets[j + 1])
                    .fold(self.diagonal[j], |sum, p| sum + self.pairs[reverse[p]])
            })
            .collect()
    }
}

/// `∂V_i/∂x_j` of Shepard volumes `V_i = 1/S_i`, `S_i = W_ii + Σ_{j∈N(i)} W_ij`:
/// `∂V_i/∂x_j = −V_i² ∂W_ij/∂x_j = V_i² ∇W_ij` and `∂V_i/∂x_i = −V_i² Σ_j ∇W_ij`, with
/// `∇W_ij = ∇_{x_i} W(|x_i − x_j|)` the cached pair gradients (one support per pair, so
/// `∂W_ij/∂x_j = −∇W_ij`). The Hu–Adams (2006) pressure force is
/// `V_j ∇*_j p = −Σ_i p_i ∂V_i/∂x_j`.
///
/// # Panics
/// If `kernels` or `volumes` were not built on `neighbours`.
pub fn shepard_derivatives<const D: usize>(
    neighbours: &Neighbours,
    kernels: &PairKernels<D>,
    volumes: &[f64],
) -> VolumeDerivatives<D> {
    let offsets = neighbours.offsets();
    let pairs = (0..neighbours.node_count())
        .into_par_iter()
        .flat_map_iter(|i| {
            let v2 = volumes[i] * volumes[i];
            kernels.gradient[offsets[i]..offsets[i + 1]]
                .iter()
                .map(move |g| g * v2)
        })
        .collect();
    let diagonal = (0..neighbours.node_count())
        .into_par_iter()
        .map(|i| {
            let sum: Point<D> = kernels.gradient[offsets[i]..offsets[i + 1]].iter().sum();
            -sum * (volumes[i] * volumes[i])
        })
        .collect();
    VolumeDerivatives { diagonal, pairs }
}
