//! [`BoundaryModel`]: the boundary discretisation of a cloud, after the fix of its precondition.

use nalgebra::SMatrix;

use super::DiscretiseError;
use crate::cloud::{CloudSpec, PointCloud};
use crate::embedded::{
    embedded_compatibility_vectors, lattice_outside_sites, matrix_volumes, BoundaryPoints,
};
use crate::geometry::Sdf;
use crate::neighbours::{Bodies, Neighbours};
use crate::operator::{compatibility_vectors, Gradient};
use crate::volume::{node_boundary_terms, NodeBoundary, VoronoiCells};
use crate::Point;

/// Pair radius of the boundary points over `h` (over `h_i` at node `i` of a graded cloud): the
/// inside node and the removed lattice site of a boundary point are at most this far apart.
const PAIR_RADIUS_RATIO: f64 = 1.5;

/// Which boundary model an embedded cloud uses (fitted clouds always carry terms at nodes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BoundaryChoice {
    /// Boundary points on inside/outside pairs, extrapolated values, matrix volumes.
    #[default]
    Points,
    /// Boundary terms carried by the nodes whose Voronoi cell reaches the boundary.
    Nodes,
}

/// The boundary discretisation of a run, each model changed by the least amount that makes its
/// geometric precondition exact on every body (connected part of the stencil graph,
/// [`Bodies`]; without it no consistent gradient can be compatible):
/// - **terms at nodes** (fitted clouds, and embedded ones with [`BoundaryChoice::Nodes`]):
///   `Γ_j = ∫_{∂Ω ∩ cell_j} n dS` from the Voronoi cells clipped by Ω;
///   `C_j = Σ_i V_i A_ij − Γ_j`; precondition `Σ_{j∈B_k} Γ_j = 0`,
///   `Σ_{j∈B_k} Γ_j ⊗ x_j = (Σ_{i∈B_k} V_i) I` on every body `B_k`;
/// - **boundary points** (embedded clouds, the default): `b = (i, o)` where the segment from an
///   inside node to a removed lattice site crosses ∂Ω, boundary values extrapolated
///   `u_b = u_i + ∇_i u·(x_b − x_i)`, matrix volumes `M_i = V_i I − Σ_{b∈B(i)} Γ_b ⊗ (x_b − x_i)`,
///   `C_j = Σ_i M_i A_ij − Σ_{b∈B(j)} Γ_b` (`docs/theory.md` §4, Fougeron & Aubry, CMAME 2019); the
///   same precondition over the boundary points of each body.
#[derive(Clone, Debug, PartialEq)]
pub enum BoundaryModel<const D: usize> {
    /// Terms `Γ_j` carried by nodes.
    Nodes(NodeBoundary<D>),
    /// Boundary points with extrapolated values, and the matrix volumes they induce.
    Points {
        /// The fixed boundary points.
        points: BoundaryPoints<D>,
        /// `M_i` per node.
        matrix_volumes: Vec<SMatrix<f64, D, D>>,
        /// `Σ_{b∈B(j)} Γ_b` per node.
        node_vectors: Vec<Point<D>>,
        /// Relative precondition gap before the fix (worst body).
        gap_before: f64,
        /// Relative precondition gap after the fix (worst body).
        gap_after: f64,
    },
}

impl<const D: usize> BoundaryModel<D> {
    /// Builds the model: boundary points when `choice` is [`BoundaryChoice::Points`], the
    /// cloud has no boundary node and its lattice `spec` is known (the outside sites are the
    /// removed lattice sites); terms at nodes otherwise. `bodies` are the connected parts of the
    /// operator's stencil graph.
    ///
    /// # Errors
    /// Those of the outside sites, the pairing, the weight fix and the matrix volumes.
    pub fn new(
        cloud: &PointCloud<D>,
        spec: Option<&CloudSpec>,
        domain: &dyn Sdf<D>,
        cells: &VoronoiCells<D>,
        volumes: &[f64],
        bodies: &Bodies,
        choice: BoundaryChoice,
    ) -> Result<Self, DiscretiseError> {
        match (spec, choice) {
            (Some(spec), BoundaryChoice::Points) if cloud.boundary_count() == 0 => {
                let radius = PAIR_RADIUS_RATIO * cloud.spacing;
                let outside = lattice_outside_sites(domain, spec, radius)?;
                let radii: Vec<f64> = (0..cloud.len())
                    .map(|i| PAIR_RADIUS_RATIO * cloud.spacing_of(i))
                    .collect();
                let raw = BoundaryPoints::pair_within(
                    domain,
                    &cloud.points,
                    &cells.boundary_measure,
                    &outside,
                    &radii,
                )?;
                let points = raw.fixed(bodies, volumes)?;
                let gap = |p: &BoundaryPoints<D>| {
                    let g = p.precondition_gap(bodies, volumes);
                    g.zero_order.max(g.first_order)
                };
                let matrix_volumes = matrix_volumes(&cloud.points, volumes, &points)?;
                Ok(Self::Points {
                    node_vectors: points.node_boundary_vectors(cloud.len()),
                    gap_before: gap(&raw),
                    gap_after: gap(&points),
                    points,
                    matrix_volumes,
                })
            }
            _ => Ok(Self::Nodes(node_boundary_terms(
                &cloud.points,
                &cells.boundary,
                &cells.crack_faces,
                bodies,
                volumes,
            )?)),
        }
    }

    /// The matrix volumes `M_i` of boundary points, or of terms at nodes with crack faces;
    /// `None` for terms at nodes without.
    pub fn matrix_volumes(&self) -> Option<&[SMatrix<f64, D, D>]> {
        match self {
            Self::Nodes(b) => b.matrix_volumes.as_deref(),
            Self::Points { matrix_volumes, .. } => Some(matrix_volumes),
        }
    }

    /// The compatibility vectors `C_j` of `gradient`.
    pub fn compatibility_vectors(
        &self,
        gradient: &Gradient<D>,
        neighbours: &Neighbours,
        reverse: &[usize],
        volumes: &[f64],
    ) -> Vec<Point<D>> {
        match self {
            Self::Nodes(b) => match &b.matrix_volumes {
                None => compatibility_vectors(gradient, neighbours, reverse, volumes, &b.terms),
                Some(m) => {
                    embedded_compatibility_vectors(gradient, neighbours, reverse, m, &b.terms)
                }
            },
            Self::Points {
                matrix_volumes,
                node_vectors,
                ..
            } => embedded_compatibility_vectors(
                gradient,
                neighbours,
                reverse,
                matrix_volumes,
                node_vectors,
            ),
        }
    }

    /// Relative precondition gap before and after the fix.
    pub fn gaps(&self) -> (f64, f64) {
        match self {
            Self::Nodes(b) => (
                b.gap_before.zero_order.max(b.gap_before.first_order),
                b.gap_after.zero_order.max(b.gap_after.first_order),
            ),
            Self::Points {
                gap_before,
                gap_after,
                ..
            } => (*gap_before, *gap_after),
        }
    }

    /// Number of boundary points (0 for terms at nodes).
    pub fn point_count(&self) -> usize {
        match self {
            Self::Nodes(_) => 0,
            Self::Points { points, .. } => points.len(),
        }
    }
}
