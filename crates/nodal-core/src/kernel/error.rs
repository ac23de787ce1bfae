//! Errors of kernel construction.

/// What can go wrong when building a [`Kernel`](super::Kernel).
#[derive(Debug, thiserror::Error, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum KernelError {
    /// The support radius `H` is not a positive finite number.
    #[error("kernel support radius H must be positive and finite, got {0}")]
    InvalidSupport(f64),
    /// No normalisation constant is known for this dimension `D` (only 2 and 3 are supported).
    #[error("kernels are normalised for D = 2 and D = 3 only, got D = {0}")]
    UnsupportedDimension(usize),
}
