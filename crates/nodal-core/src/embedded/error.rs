//! [`EmbeddedError`]: why boundary points or their weights failed.

use crate::cloud::CloudError;
use crate::geometry::GeometryError;
use crate::neighbours::NeighbourError;
use crate::volume::VolumeError;

/// Why boundary points, their weights or their compatibility vectors could not be made (the
/// embedded corrections fail with a [`CorrectionError`](crate::correction::CorrectionError)).
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum EmbeddedError {
    /// Two inputs that must describe the same nodes (or boundary points) differ in length.
    #[error("{what} has {len} entries, expected {expected}")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The expected length.
        expected: usize,
    },
    /// A node whose cell touches `∂Ω` (`s_i > 0`) has no outside site at all to pair with.
    #[error("node {node} touches the boundary but there is no outside site to pair it with")]
    NoOutsideSite {
        /// The inside node.
        node: usize,
    },
    /// `∇φ` vanishes or is not finite at a boundary point.
    #[error("no normal at the boundary point of node {node} (|∇φ| is 0 or not finite)")]
    NoNormal {
        /// The inside node of the pair.
        node: usize,
    },
    /// The pair radius must be positive and finite.
    #[error("pair radius must be positive and finite, got {0}")]
    InvalidRadius(f64),
    /// Outside sites can only be regenerated for lattice layouts.
    #[error("outside sites can only be regenerated for lattice and jittered layouts")]
    NotALattice,
    /// The generator's lattice could not be rebuilt.
    #[error(transparent)]
    Cloud(#[from] CloudError),
    /// A root of `φ` along a pair could not be bracketed.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The site search failed.
    #[error(transparent)]
    Neighbours(#[from] NeighbourError),
    /// The minimal-norm fix of the weights failed.
    #[error(transparent)]
    Volume(#[from] VolumeError),
}
