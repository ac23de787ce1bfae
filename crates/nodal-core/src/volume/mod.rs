//! Nodal volumes `V_i` and boundary weights `Γ_b = s_b n_b` (`docs/theory.md` §1, §4).
//!
//! * [`shepard_volumes`] — `V_i = 1 / Σ_j W_ij`, from cached pair kernels;
//! * [`voronoi_cells_2d`] — Voronoi cells clipped by the domain, exact in 2D up to a
//!   tolerance-driven refinement of curved arcs: `V_i = |cell_i ∩ Ω|`,
//!   `Γ_i = ∫_{∂Ω ∩ cell_i} n dS`, `s_i = ∫_{∂Ω ∩ cell_i} dS`;
//!   [`voronoi_cells_2d_cracked`] also cuts the cells by cracks, whose faces join `∂Ω`;
//!   [`voronoi_cells_2d_reach`] certifies the cells of variable-support stencils node by node;
//! * [`voronoi_cells_3d`] — the same quantities in 3D by a background sub-grid;
//! * [`fix_boundary_weights`] — the minimal-norm change of the `s_b` that enforces the
//!   geometric precondition `Σ_b s_b n_b = 0`, `Σ_b s_b n_b ⊗ x_b = (Σ_i V_i) I`;
//!   [`precondition_gap`] measures it; [`fix_body_boundary_weights`] and
//!   [`body_precondition_gap`] do the same on every body (connected part) of a cloud, and
//!   [`node_boundary_terms`] applies them to the boundary terms carried by nodes;
//! * [`partition_volumes`] — partition-of-unity volumes `V_i = ∫_Ω φ_i dV` (MLS shape
//!   functions on a background [`IntegrationGrid`]) with their derivatives `∂V_i/∂x_j`;
//!   [`shepard_derivatives`] and [`voronoi_derivatives_2d`] give those of Shepard and 2D
//!   Voronoi volumes ([`VolumeDerivatives`]);
//! * [`VoronoiCellsIn`] picks the 2D or 3D construction for generic code.
//!
//! Every driver runs per node (or per grid slab) on rayon and each task writes only its own
//! output, so the results are identical to serial runs.

mod cell2d;
mod clip2d;
mod crack2d;
mod derivatives;
mod dimension;
mod error;
mod fix;
mod fix_vectors;
mod node_boundary;
mod partition;
mod shepard;
mod voronoi2d;
mod voronoi3d;
mod voronoi_derivatives2d;

#[cfg(test)]
mod tests2d;
#[cfg(test)]
mod tests3d;
#[cfg(test)]
mod tests_crack;
#[cfg(test)]
mod tests_derivatives;
#[cfg(test)]
mod tests_fix;
#[cfg(test)]
mod tests_fix_vectors;

pub use derivatives::{shepard_derivatives, VolumeDerivatives};
pub use dimension::{Dim, VoronoiCellsIn};
pub use error::VolumeError;
pub use fix::{
    body_precondition_gap, fix_body_boundary_weights, fix_boundary_weights, precondition_gap,
    PreconditionGap,
};
pub use fix_vectors::fix_boundary_vectors;
pub use node_boundary::{node_boundary_terms, NodeBoundary};
pub use partition::{partition_volumes, shape_functions, IntegrationGrid, PartitionVolumes};
pub use shepard::shepard_volumes;
pub use voronoi2d::{voronoi_cells_2d, voronoi_cells_2d_cracked, voronoi_cells_2d_reach};
pub use voronoi3d::voronoi_cells_3d;
pub use voronoi_derivatives2d::voronoi_derivatives_2d;

use crate::neighbours::Neighbours;
use crate::Point;

/// Voronoi volumes and boundary weights of a cloud restricted to `Ω`.
///
/// Both `Γ_i` and `s_i` are kept, because they differ where `∂Ω ∩ cell_i` is not flat: at a
/// corner node of the unit square `Γ = (−h/2, −h/2)` but `s = h`. `Γ_i` is what the discrete
/// Stokes formula and the geometric precondition need (it telescopes: `Σ_i Γ_i = ∮ n dS = 0`
/// exactly), while `s_i` is the right weight for boundary integrals of scalars
/// (`Σ_b s_b g_b ≈ ∫ g dS`, Neumann loads, Nitsche terms). A unit normal per node is
/// `n_i = Γ_i / |Γ_i|`; writing `Γ_i = s_i n_i` would then mis-measure corner lengths.
#[derive(Clone, Debug, PartialEq)]
pub struct VoronoiCells<const D: usize> {
    /// `V_i`: measure of `cell_i ∩ Ω`.
    pub volumes: Vec<f64>,
    /// `Γ_i = ∫_{∂Ω ∩ cell_i} n dS` (outward), zero for cells not touching `∂Ω`. For a fitted
    /// cloud these are the boundary weights `Γ_b` at the boundary nodes.
    pub boundary: Vec<Point<D>>,
    /// `s_i = ∫_{∂Ω ∩ cell_i} dS`, the scalar boundary measure.
    pub boundary_measure: Vec<f64>,
    /// The parts of the `Γ_i` that lie on crack faces, ascending by node (empty without cracks).
    pub crack_faces: Vec<CrackFace<D>>,
}

/// The part `Γᶜ_j = ∫_{faces ∩ cell_j} n dS` of a node's boundary term `Γ_j` that lies on crack
/// faces, and the centre `x̄_j = ∫ x dS / ∫ dS` of those faces. The faces are at `x̄_j`, not at
/// the node: a node beside a crack sits about `h/2` off it, and the two faces of a crack, which
/// coincide, carry `Γᶜ ⊗ x̄` that cancel where `Γᶜ ⊗ x_j` would not (`docs/theory.md` §7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrackFace<const D: usize> {
    /// The node `j`.
    pub node: usize,
    /// `Γᶜ_j`.
    pub term: Point<D>,
    /// `x̄_j`.
    pub centre: Point<D>,
}

impl<const D: usize> VoronoiCells<D> {
    /// `Σ_i V_i`.
    pub fn total_volume(&self) -> f64 {
        self.volumes.iter().sum()
    }

    /// Indices of the nodes whose cell touches `∂Ω` (`s_i > 0`).
    pub fn boundary_nodes(&self) -> Vec<usize> {
        (0..self.boundary_measure.len())
            .filter(|&i| self.boundary_measure[i] > 0.0)
            .collect()
    }
}

/// Same node count in `points` and `neighbours`, finite coordinates.
fn check_inputs<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
) -> Result<(), VolumeError> {
    if neighbours.node_count() != points.len() {
        return Err(VolumeError::LengthMismatch {
            what: "neighbours",
            len: neighbours.node_count(),
            expected: points.len(),
        });
    }
    match points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        Some(node) => Err(VolumeError::NonFinitePoint { node }),
        None => Ok(()),
    }
}
