//! Errors of the neighbour search.

/// Why a neighbour search (or a CSR stencil set) was rejected.
///
/// Every variant carries the offending value so that the caller can report it without
/// re-deriving it.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum NeighbourError {
    /// The uniform support radius `H` is not a finite number `> 0`.
    #[error("support radius must be finite and > 0, got {0}")]
    InvalidRadius(f64),
    /// The support radius `H_i` of node `index` is not a finite number `> 0`.
    #[error("support radius of node {index} must be finite and > 0, got {radius}")]
    InvalidNodeRadius {
        /// Index of the node.
        index: usize,
        /// The rejected radius.
        radius: f64,
    },
    /// A coordinate of node `index` is NaN or infinite.
    #[error("node {index} has a non-finite coordinate: {coordinates:?}")]
    NonFinitePoint {
        /// Index of the node.
        index: usize,
        /// All coordinates of the node.
        coordinates: Vec<f64>,
    },
    /// More nodes than `u32` indices can address (`u32::MAX`).
    #[error("{0} nodes exceed the limit of u32::MAX = 4294967295")]
    TooManyNodes(usize),
    /// The number of radii differs from the number of points.
    #[error("{radii} radii given for {points} points")]
    RadiusCount {
        /// Number of points.
        points: usize,
        /// Number of radii.
        radii: usize,
    },
    /// A CSR pair list handed to [`Neighbours::from_csr`](super::Neighbours::from_csr) breaks
    /// one of its invariants; the message says which one and where.
    #[error("invalid CSR stencil set: {0}")]
    InvalidCsr(String),
    /// The bounding box of the cloud is so large that its extent along `axis` overflows `f64`,
    /// so no cell grid can cover it.
    #[error("bounding box extent {extent} along axis {axis} is not finite: no cell grid fits")]
    TooManyCells {
        /// The axis whose extent overflowed.
        axis: usize,
        /// The extent `max − min` (infinite).
        extent: f64,
    },
    /// kiddo rejected the tree construction (message from kiddo).
    #[error("kd-tree construction failed: {0}")]
    KdTree(String),
}
