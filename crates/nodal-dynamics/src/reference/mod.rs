//! Reference problems with published or analytic answers, set up through the library alone:
//! what the examples, the benches and the validation tests of this crate run.

mod bar;
mod column;
mod plate;

use nodal_core::cloud::CloudError;
use nodal_core::discretise::DiscretiseError;
use nodal_core::geometry::GeometryError;
use nodal_core::kernel::KernelError;
use thiserror::Error;

pub use bar::{uniaxial_stress_state, StretchedBar};
pub use column::TwistingColumn;
pub use plate::OscillatingPlate;

/// Why a reference problem could not be set up.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ReferenceError {
    /// The cloud could not be generated.
    #[error(transparent)]
    Cloud(#[from] CloudError),
    /// The cloud could not be discretised.
    #[error(transparent)]
    Discretise(#[from] DiscretiseError),
    /// The dimensions are not a box.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The kernel's support is not usable.
    #[error(transparent)]
    Kernel(#[from] KernelError),
}
