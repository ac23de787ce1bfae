//! `nodal-core`: the building blocks of meshless discretisation with nodal integration.
//!
//! The pipeline is one-directional: [`geometry`] (signed distance, CSG) → [`cloud`] (nodes that
//! fill a domain at spacing `h`) → [`neighbours`] (stencils `N(i) = {j : |x_j − x_i| < H}`) →
//! [`kernel`] (`W_ij`, `∇W_ij` on the pairs) → [`volume`] → [`operator`] (gradients and their
//! compatibility) → [`embedded`] (boundary points and matrix volumes for clouds without boundary
//! nodes) and [`correction`] (the exact and approximate compatibility corrections, with boundary
//! terms at nodes or at boundary points); [`discretise`] runs these steps for one cloud, and
//! [`adapt`] moves the nodes of a cloud by the uniform-pressure flow until its operators are
//! nearly compatible. Every item is generic over the dimension `D` (2 or 3). Alongside,
//! [`expression`] parses user expressions `f(x, y, z, t)` (sources, boundary data, exact
//! solutions) and evaluates them with exact gradients and Hessians, and [`cholesky`] factors the
//! sparse systems of the exact correction and of the static solvers, sizing each factor before
//! it is allocated.

#![warn(missing_docs)]

pub mod adapt;
pub mod cholesky;
pub mod cloud;
pub mod correction;
pub mod discretise;
pub mod embedded;
pub mod expression;
pub mod geometry;
pub mod kernel;
pub mod neighbours;
pub mod operator;
pub mod quadrature;
pub mod volume;

/// A point or vector of `R^D`.
pub type Point<const D: usize> = nalgebra::SVector<f64, D>;
