//! [`CorrectionError`]: why a compatibility correction failed.

/// Why a correction (fitted or embedded, exact or approximate) failed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CorrectionError {
    /// The base gradient must be linearly consistent (RSPH1, MLS).
    #[error("the correction needs a linearly consistent gradient; node {node} has consistency error {error:.3e}")]
    NotLinearlyConsistent {
        /// First offending node.
        node: usize,
        /// `‖Σ_j a_ij ⊗ (x_j − x_i) − I‖`.
        error: f64,
    },
    /// A body (a connected component of the stencil graph,
    /// [`Bodies`](crate::neighbours::Bodies)) has fewer than `D + 1` nodes, or all its nodes on
    /// a line / plane: its affine null space of `S` cannot be pinned.
    #[error("body {body} ({nodes} nodes) has no {needed} nodes in general position to pin the affine null space of the correction")]
    Degenerate {
        /// The body, numbered as [`Bodies`](crate::neighbours::Bodies).
        body: usize,
        /// Its node count.
        nodes: usize,
        /// `D + 1`.
        needed: usize,
    },
    /// The sparse Cholesky factorisation of the reduced `S` failed.
    #[error("the sparse Cholesky factorisation of S failed: {0}")]
    Factorisation(String),
    /// The Cholesky factor of `S` would take more memory than allowed (found by the symbolic
    /// analysis, before the numeric factorisation allocates it).
    #[error("the exact correction's Cholesky factor of S is too large: {0}")]
    FactorTooLarge(#[from] crate::cholesky::FactorTooLarge),
    /// Two inputs that must describe the same nodes (or pairs) differ in length.
    #[error("{what} has {len} entries, expected {expected}")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The expected length.
        expected: usize,
    },
    /// A matrix volume `M_i` is singular (`M_i M_iᵀ` must be positive definite).
    #[error("matrix volume of node {node} is singular (condition {condition:e})")]
    SingularMatrixVolume {
        /// The node.
        node: usize,
        /// Frobenius condition number `‖M_i‖_F ‖M_i⁻¹‖_F` (`inf` if not invertible).
        condition: f64,
    },
}
