//! Operators derived from nodal volumes alone (`docs/theory.md` §5): the dual gradient
//! `V_j (∇*f)_j = −Σ_i f_i ∂V_i/∂x_j` as a [`Gradient`], and the primal divergence of the Lie
//! derivative.

use rayon::prelude::*;

use super::Gradient;
use crate::neighbours::Neighbours;
use crate::volume::VolumeDerivatives;
use crate::Point;

/// The gradient `a_ji = −(∂V_i/∂x_j) / V_j` (row `j`, neighbour `i`): the dual gradient of the
/// volumes, `V_j (∇*f)_j = −Σ_i f_i ∂V_i/∂x_j`, in difference form
/// `Σ_i a_ji (f_i − f_j)`. The difference form drops `−f_j (∂V_tot/∂x_j)/V_j`, which vanishes
/// when the volumes sum to a constant (Voronoi, partition of unity); for Shepard volumes it is
/// the uniform-pressure term, and the difference form is its zero-order-consistent part.
///
/// Properties (tested in `operator/tests/volume.rs`):
/// - **compatibility from translation invariance**: with the boundary terms
///   `Γ_j = B_j = −Σ_i ∂V_j/∂x_i` ([`VolumeDerivatives::translation_rate`]), the dual of this
///   gradient satisfies `∇̃*1 = 0` exactly when `Σ_i ∂V_i/∂x_j = 0`;
/// - **consistency from reproduction**: exact on every field the volumes' shape functions
///   reproduce (linear fields for partition-of-unity volumes of order-1 MLS functions), not
///   for Shepard or Voronoi volumes.
///
/// `reverse` maps pair `(j, i)` to `(i, j)` ([`reverse_pairs`](super::reverse_pairs)); one
/// gather per row, so the parallel result equals the serial one.
///
/// # Panics
/// If the inputs were not built on `neighbours`.
pub fn volume_gradient<const D: usize>(
    neighbours: &Neighbours,
    reverse: &[usize],
    volumes: &[f64],
    derivatives: &VolumeDerivatives<D>,
) -> Gradient<D> {
    assert_eq!(reverse.len(), neighbours.pair_count(), "reverse pairs");
    assert_eq!(
        derivatives.pairs.len(),
        neighbours.pair_count(),
        "derivatives"
    );
    let offsets = neighbours.offsets();
    let coefficients = (0..neighbours.node_count())
        .into_par_iter()
        .flat_map_iter(|j| {
            let scale = -1.0 / volumes[j];
            (offsets[j]..offsets[j + 1]).map(move |p| derivatives.pairs[reverse[p]] * scale)
        })
        .collect();
    Gradient { coefficients }
}

/// The primal divergence of the Lie derivative with Ω held fixed:
/// `V_i (∇·v)_i = ∂V_i/∂x_i·v_i + Σ_{j∈N(i)} ∂V_i/∂x_j·v_j`, the rate of change of `V_i` when
/// the nodes move with velocities `v`. When Ω follows the nodes the domain term `B_i·v` adds to
/// it for the nodes whose volume sees `∂Ω`; for the others this is the whole divergence.
/// Translation invariance makes it vanish on constant `v` (away from `∂Ω`), and affine
/// covariance `V_i(Bx, BΩ) = det(B) V_i` makes it `tr B` on `v = Bx`.
///
/// # Panics
/// If the inputs were not built on `neighbours`.
pub fn volume_divergence<const D: usize>(
    neighbours: &Neighbours,
    volumes: &[f64],
    derivatives: &VolumeDerivatives<D>,
    v: &[Point<D>],
) -> Vec<f64> {
    let offsets = neighbours.offsets();
    (0..neighbours.node_count())
        .into_par_iter()
        .map(|i| {
            let own = derivatives.diagonal[i].dot(&v[i]);
            let rate = neighbours
                .neighbours(i)
                .iter()
                .zip(&derivatives.pairs[offsets[i]..offsets[i + 1]])
                .fold(own, |sum, (&j, d)| sum + d.dot(&v[j as usize]));
            rate / volumes[i]
        })
        .collect()
}
