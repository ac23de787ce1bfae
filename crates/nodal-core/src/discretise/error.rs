//! [`DiscretiseError`]: why the discrete operators of a cloud could not be built.

use crate::correction::CorrectionError;
use crate::embedded::EmbeddedError;
use crate::kernel::KernelError;
use crate::neighbours::NeighbourError;
use crate::operator::OperatorError;
use crate::volume::VolumeError;

/// Why [`discretise`](super::discretise) failed; each variant names its stage.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum DiscretiseError {
    /// The neighbour search.
    #[error("neighbour search: {0}")]
    Neighbours(#[from] NeighbourError),
    /// The per-node supports of a graded cloud.
    #[error("kernel: {0}")]
    Kernel(#[from] KernelError),
    /// Voronoi cells, boundary terms at nodes or their fix.
    #[error("nodal volumes: {0}")]
    Volumes(#[from] VolumeError),
    /// Voronoi cells that no stencil radius certified.
    #[error("Voronoi cells are not certified even with stencils of radius {radius} (the cloud is very irregular)")]
    UncertifiedCells {
        /// The largest radius tried.
        radius: f64,
    },
    /// Boundary points, their weights or matrix volumes.
    #[error("embedded boundary: {0}")]
    Embedded(#[from] EmbeddedError),
    /// The gradient (a singular moment matrix or quadratic fit).
    #[error("gradient: {0}")]
    Gradient(#[from] OperatorError),
    /// The compatibility correction (with terms at nodes or boundary points).
    #[error("correction: {0}")]
    Correction(#[from] CorrectionError),
    /// A combination this version does not offer.
    #[error("{0}")]
    Unsupported(&'static str),
    /// A combination of choices refused whatever the cloud
    /// ([`DiscretisationSpec::check`](super::DiscretisationSpec::check)).
    #[error("{0}")]
    Conflict(#[from] super::SpecConflict),
}
