//! [`VolumeError`]: why nodal volumes or boundary weights could not be computed.

use crate::geometry::GeometryError;

/// Why nodal volumes or boundary weights could not be computed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum VolumeError {
    /// Two inputs that must describe the same nodes have different lengths.
    #[error("{what} has {len} entries, expected {expected}")]
    LengthMismatch {
        /// Which input is too short or too long.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The expected length.
        expected: usize,
    },
    /// A node has a NaN or infinite coordinate.
    #[error("node {node} has a non-finite coordinate")]
    NonFinitePoint {
        /// Index of the node.
        node: usize,
    },
    /// The stencil does not certify the Voronoi cell of `node`: a vertex of the clipped cell lies
    /// at `distance ≥ limit = ρ / 2` from `x_i` (`ρ` the longest stencil pair of the cloud), so a node
    /// outside the stencil might cut the cell. Use a larger support radius.
    #[error(
        "Voronoi cell of node {node} is not certified by its stencil: a vertex lies at \
         {distance:.3e} from the node, limit {limit:.3e} (half the stencil radius)"
    )]
    UncertifiedCell {
        /// Index of the node.
        node: usize,
        /// Distance of the farthest cell vertex from the node.
        distance: f64,
        /// Half the stencil radius, `ρ / 2`.
        limit: f64,
    },
    /// A geometric query failed while clipping the cell of `node`.
    #[error("geometry query failed for the cell of node {node}: {source}")]
    Geometry {
        /// Index of the node.
        node: usize,
        /// The underlying error.
        source: GeometryError,
    },
    /// The nearest-node search over the cloud could not be built.
    #[error("cannot search the nearest nodes of the cloud: {0}")]
    NearestNodes(String),
    /// The signed distance of the domain jumps between two neighbouring sub-cells of the
    /// background grid, from inside the boundary layer to beyond it: it is not a distance there
    /// (a shape whose coordinates lose precision, for example), so the cells cannot be clipped.
    #[error(
        "the signed distance of the domain jumps near {point:?}: it is not a distance at the \
         scale of the grid there (check the coordinates of the shapes)"
    )]
    DistanceJump {
        /// The centre of the sub-cell inside the layer.
        point: Vec<f64>,
    },
    /// The domain's bounding box is not finite.
    #[error("the domain is unbounded; intersect it with a box")]
    UnboundedDomain,
    /// `samples_per_spacing` must be at least 1.
    #[error("samples_per_spacing must be at least 1, got {0}")]
    InvalidSamples(usize),
    /// The background grid would have too many sub-cells.
    #[error("the background grid would have {cells:.3e} sub-cells; reduce samples_per_spacing")]
    TooManySubcells {
        /// Number of sub-cells requested.
        cells: f64,
    },
    /// No node has a neighbour, so no spacing can be inferred.
    #[error("no node has a neighbour: cannot infer the spacing")]
    NoNeighbours,
    /// The geometric precondition cannot be met by changing the scalar weights alone: after the
    /// least-norm solve, `‖A s' − c‖ / ‖c‖ = residual`.
    #[error(
        "the geometric precondition cannot be met by the boundary weights: relative residual \
         {residual:.3e} after the least-norm fix (constraint rank {rank})"
    )]
    InconsistentPrecondition {
        /// Relative residual of the constraints after the fix.
        residual: f64,
        /// Numerical rank of the constraint matrix.
        rank: usize,
    },
    /// The nodes carrying boundary vectors of body `body` lie in one hyperplane, so no change of
    /// the vectors in proportion to their size can meet the geometric precondition.
    #[error("the boundary vectors of body {body} lie in one hyperplane: the body has no volume")]
    FlatBoundary {
        /// The body.
        body: usize,
    },
    /// A node lies on a crack line within the crack: it has no side.
    #[error("node {node} lies on crack {crack}: move the cloud or the crack off each other")]
    NodeOnCrack {
        /// Index of the node.
        node: usize,
        /// Index of the crack.
        crack: usize,
    },
    /// The piece of the cell of `node` beyond a crack has no visible node on its side of the
    /// crack to take it.
    #[error("the piece of the cell of node {node} beyond crack {crack} has no node on its side to take it")]
    OrphanPiece {
        /// Index of the node.
        node: usize,
        /// Index of the crack.
        crack: usize,
    },
    /// Cracks are straight segments of 2D domains.
    #[error("cracks are supported in 2D only")]
    CracksIn3d,
    /// The integration grid of partition-of-unity volumes needs cells and points.
    #[error(
        "the integration grid needs at least 1 cell per spacing and 1 point per cell, got \
         {cells_per_spacing} cells per spacing and order {order}"
    )]
    InvalidGrid {
        /// Cells per spacing asked for.
        cells_per_spacing: usize,
        /// Gauss points per cell and axis asked for.
        order: usize,
    },
    /// The MLS moment matrix is singular at a quadrature point: too few nodes cover it.
    #[error(
        "the shape functions are undefined at {point:?}: fewer than D + 1 nodes in general \
         position lie within the kernel support (increase the support)"
    )]
    NoPartitionOfUnity {
        /// The quadrature point.
        point: Vec<f64>,
    },
    /// Voronoi volume derivatives exist for exact 2D cells only.
    #[error("Voronoi volume derivatives are not available for {0}: use partition-of-unity or Shepard volumes")]
    NoVoronoiDerivatives(&'static str),
    /// The integration grid of partition-of-unity volumes would have too many points.
    #[error("the integration grid would have {points:.3e} quadrature points; reduce operators.integration_cells or operators.integration_order")]
    TooManyQuadraturePoints {
        /// Points requested.
        points: f64,
    },
}
