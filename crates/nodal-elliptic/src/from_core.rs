//! The link from `nodal-core`: the boundary samples and the borrowed [`Discretisation`] of a
//! [`nodal_core::discretise::Discretisation`], and the Dirichlet method that suits them.

use nodal_core::cloud::PointCloud;
use nodal_core::discretise::{BoundaryModel, DiscretisationSpec, VolumeChoice};
use nodal_core::geometry::{BoundaryQuadraturePoint, Sdf};
use nodal_core::kernel::Kernel;
use nodal_core::volume::IntegrationGrid;

use crate::{BoundarySamples, DirichletMethod, Discretisation, EllipticError};

impl<const D: usize> BoundarySamples<D> {
    /// The boundary samples of the operators `operators` that [`discretise`] built for `cloud`
    /// with `kernel`, `domain` and `spec`:
    /// - with classical volumes, the boundary model as it is: its terms at nodes
    ///   ([`at_nodes`](Self::at_nodes), fitted clouds) or its boundary points
    ///   ([`from_points`](Self::from_points), embedded clouds);
    /// - with partition-of-unity volumes ([`VolumeChoice::Integrated`]), a Gauss quadrature of
    ///   `∂Ω` on pieces of length `h / cells_per_spacing` with `order + 2` points per piece (two
    ///   more than the volumes' rule), sampled by the shape functions of the volumes
    ///   ([`interpolated`](Self::interpolated), `docs/theory.md` §5), so that the boundary data
    ///   meet the same `φ_k` as the volumes.
    ///
    /// [`discretise`]: nodal_core::discretise::discretise
    ///
    /// # Errors
    /// [`EllipticError::NoBoundaryQuadrature`] for partition-of-unity volumes on a domain
    /// without a boundary quadrature (boxes and 2D disks have one);
    /// [`EllipticError::BoundarySamples`] when a quadrature point cannot be interpolated.
    pub fn from_core(
        cloud: &PointCloud<D>,
        operators: &nodal_core::discretise::Discretisation<D>,
        kernel: &Kernel<D>,
        domain: &dyn Sdf<D>,
        spec: &DiscretisationSpec,
    ) -> Result<Self, EllipticError> {
        match spec.volumes {
            VolumeChoice::Integrated(grid) => {
                let quadrature = partition_boundary_quadrature(domain, cloud.spacing, grid)?;
                let (points, neighbours) = (&cloud.points, &operators.neighbours);
                Self::interpolated(points, neighbours, kernel, &quadrature, &spec.cracks)
                    .map_err(EllipticError::BoundarySamples)
            }
            VolumeChoice::Shepard | VolumeChoice::Voronoi => Ok(match &operators.boundary {
                BoundaryModel::Nodes(b) => Self::from_node_boundary(&cloud.points, b),
                BoundaryModel::Points { points, .. } => Self::from_points(points),
            }),
        }
    }
}

/// The boundary quadrature of partition-of-unity volumes on the grid `grid` at spacing `h`:
/// pieces of `h / cells_per_spacing`, `order + 2` Gauss points per piece and direction.
fn partition_boundary_quadrature<const D: usize>(
    domain: &dyn Sdf<D>,
    spacing: f64,
    grid: IntegrationGrid,
) -> Result<Vec<BoundaryQuadraturePoint<D>>, EllipticError> {
    let length = spacing / grid.cells_per_spacing as f64;
    domain
        .boundary_quadrature(length, grid.order + 2)
        .ok_or(EllipticError::NoBoundaryQuadrature)
}

impl<'a, const D: usize> Discretisation<'a, D> {
    /// The operators `operators` of `cloud` (nodes, spacings) with the boundary samples
    /// `boundary`, usually [`BoundarySamples::from_core`] of the same operators: stencils,
    /// volumes `V_i` and gradient `a_ij` of `operators`, `h` and the local `h_i` of `cloud`.
    pub fn from_core(
        cloud: &'a PointCloud<D>,
        operators: &'a nodal_core::discretise::Discretisation<D>,
        boundary: &'a BoundarySamples<D>,
    ) -> Self {
        Self {
            points: &cloud.points,
            neighbours: &operators.neighbours,
            volumes: &operators.volumes,
            gradient: &operators.gradient,
            boundary,
            spacing: cloud.spacing,
            node_spacing: cloud.node_spacing.as_deref(),
        }
    }
}

impl DirichletMethod {
    /// The Dirichlet method that suits the samples `samples` of `operators`:
    /// [`Strong`](Self::Strong) where every sample sits on its node (terms at nodes: fitted
    /// clouds), [`Nitsche`](Self::Nitsche) with `penalty` on boundary points of embedded clouds
    /// (`u_b = u_i + ∇_i u·(x_b − x_i)`, `docs/theory.md` §4) and on interpolated samples
    /// (`u_b = Σ_k φ_k(x_b) u_k`, §5), where no node carries the value.
    pub fn default_for<const D: usize>(
        operators: &nodal_core::discretise::Discretisation<D>,
        samples: &BoundarySamples<D>,
        penalty: f64,
    ) -> Self {
        match &operators.boundary {
            BoundaryModel::Nodes(_) if samples.rows.is_none() => Self::Strong,
            BoundaryModel::Nodes(_) | BoundaryModel::Points { .. } => Self::Nitsche { penalty },
        }
    }
}
