//! Errors of operator construction.

/// What can go wrong when building an operator.
#[derive(Debug, thiserror::Error, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum OperatorError {
    /// An input array does not have one entry per node (or per pair).
    #[error("{what} has {found} entries, expected {expected}")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Entries required by the stencils.
        expected: usize,
        /// Entries given.
        found: usize,
    },
    /// A nodal volume is not a positive finite number.
    #[error("volume of node {node} must be positive and finite, got {volume}")]
    InvalidVolume {
        /// The offending node.
        node: usize,
        /// Its volume.
        volume: f64,
    },
    /// The moment matrix of a node (RSPH1 `B_i⁻¹`, MLS `M_i`) is singular or its condition
    /// number exceeds [`MAX_MOMENT_CONDITION`](crate::kernel::MAX_MOMENT_CONDITION): the stencil
    /// has too few weighted neighbours, or they are (nearly) collinear / coplanar.
    #[error(
        "moment matrix of node {node} is singular or ill-conditioned (condition {condition:e}): a larger support may help"
    )]
    SingularMoment {
        /// The node with the lowest index whose moment matrix failed.
        node: usize,
        /// Its Frobenius condition number `‖M‖_F ‖M⁻¹‖_F` (`inf` if not invertible).
        condition: f64,
    },
    /// The quadratic fit of [`mls2_row`](super::mls2_row) at a node is singular or its
    /// condition exceeds [`MAX_MOMENT_CONDITION`](crate::kernel::MAX_MOMENT_CONDITION): a
    /// quadratic needs three distinct positions along every axis in the stencil, so a section
    /// two particles thick cannot carry it, whatever the support.
    #[error(
        "the quadratic fit (mls2) of node {node} is singular or ill-conditioned (condition {condition:e}): mls2 needs at least three particles across every section and {needed} neighbours in general position"
    )]
    SingularQuadraticFit {
        /// The node with the lowest index whose fit failed.
        node: usize,
        /// The Frobenius condition number of its moment matrix (`inf` if not invertible).
        condition: f64,
        /// The unknowns of the fit less one: the fewest neighbours it needs.
        needed: usize,
    },
    /// [`GradientKind::Volume`](super::GradientKind::Volume) is built from the derivatives of
    /// the volumes ([`volume_gradient`](super::volume_gradient)), not from kernels.
    #[error(
        "the volume gradient is built from volume derivatives (volume_gradient), not from kernels"
    )]
    NeedsVolumeDerivatives,
}
