//! `nodal`: meshless discretisation with nodal integration.
//!
//! This facade re-exports the workspace crates so that a user depends on one crate:
//! - [`core`] (`nodal-core`): geometry, point clouds, kernels, neighbour search;
//! - [`elliptic`] (`nodal-elliptic`): diffusion and linear elasticity with nodal integration;
//! - [`dynamics`] (`nodal-dynamics`): explicit dynamics of elastic solids in large deformation;
//! - [`cli`] (`nodal-cli`): the case-file driver behind the `nodal` binary, usable as a library.
pub use nodal_cli as cli;
pub use nodal_core as core;
pub use nodal_dynamics as dynamics;
pub use nodal_elliptic as elliptic;
