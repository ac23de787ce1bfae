//! [`AdaptError`]: why a cloud could not be adapted.

use crate::discretise::DiscretiseError;

/// Why [`adapt`](super::adapt) failed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum AdaptError {
    /// A parameter of [`AdaptSpec`](super::AdaptSpec) out of its range; `parameter` is the
    /// field's name (the key of `[adapt]` in a case file).
    #[error("{parameter} = {value} is out of range: {allowed}")]
    InvalidParameter {
        /// The field of [`AdaptSpec`](super::AdaptSpec).
        parameter: &'static str,
        /// The offending value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The operators of the initial or of a moved cloud could not be built.
    #[error("adaptation, iteration {iteration}: {source}")]
    Discretise {
        /// The iteration (0: the initial cloud).
        iteration: usize,
        /// The failure.
        source: DiscretiseError,
    },
}
