//! Meshless operators on a cloud, as per-pair coefficients on the stencils.
//!
//! A gradient is stored in difference form, `∇_i u = Σ_{j ∈ N(i)} a_ij (u_j − u_i)`, one vector
//! `a_ij ∈ R^D` per directed pair of the CSR list (self excluded). In the notation of
//! `docs/theory.md`, `A_ij = a_ij` for `j ≠ i` and `A_ii = −Σ_j a_ij`, so every operator of this form
//! is zero-order consistent by construction.
//!
//! - [`build_gradient`] builds the classical gradients of [`GradientKind`] (SPH, RSPH0, RSPH1,
//!   MLS, MLS2) from [`PairKernels`] and nodal volumes; the per-node rules are [`sph_row`],
//!   [`rsph0_row`], [`rsph1_row`], [`mls_row`], [`mls2_row`], each reading a [`Stencil`].
//! - [`dual_gradient`], [`divergence`], [`compatibility_vectors`] and [`compatibility`] give the
//!   discrete integration by parts and the compatibility defect `‖∇*1‖` (`docs/theory.md` §1).
//! - [`volume_gradient`] and [`volume_divergence`] derive the dual gradient and the primal
//!   divergence from nodal volumes and their derivatives (`docs/theory.md` §5).
//!
//! The corrections that make a linearly consistent gradient compatible are in
//! [`correction`](crate::correction).

mod build;
mod dual;
mod error;
mod gradient;
mod kind;
mod mls;
mod mls2;
mod rsph0;
mod rsph1;
mod sph;
mod stencil;
mod volume;

pub use build::build_gradient;
pub use dual::{
    compatibility, compatibility_over, compatibility_vectors, divergence, dual_gradient,
    reverse_pairs, Compatibility,
};
pub use error::OperatorError;
pub use gradient::Gradient;
pub use kind::GradientKind;
pub use mls::mls_row;
pub use mls2::mls2_row;
// Defined in `kernel` (below both the operators and the volumes); kept here, where the
// operators read it, for the other crates that name it so.
pub use crate::kernel::PairKernels;
pub use rsph0::rsph0_row;
pub use rsph1::rsph1_row;
pub use sph::sph_row;
pub use stencil::Stencil;
pub use volume::{volume_divergence, volume_gradient};

#[cfg(test)]
pub(crate) mod tests;
