//! `nodal-elliptic`: static weak forms with nodal integration on the operators of `nodal-core`,
//! assembled symmetrically and solved with faer (`docs/theory.md` §1, §4).
//!
//! A [`Discretisation`] gathers nodes, stencils, volumes `V_i`, a gradient in difference form and
//! [`BoundarySamples`]; [`Discretisation::from_core`] and [`BoundarySamples::from_core`] take
//! them from the operators of `nodal_core::discretise`, and [`DirichletMethod::default_for`]
//! picks strong or Nitsche Dirichlet values to suit the samples. Problems ([`Diffusion`],
//! [`LinearElasticity`]) build one local form per integration node `i` (its gradient or strain
//! rows over `[i, N(i)…]` and, for Nitsche, the rows of its boundary samples) and assemble
//! `K = Σ_i L_iᵀ C_i L_i` gather-style on the symbolic 2-ring [`Pattern`] (no triplet list; one
//! rayon task per row, so parallel equals serial bit for bit). [`solve`] is the one static solve
//! of a [`StaticProblem`]: pattern, assembly, then [`solve_system`], which eliminates strong
//! Dirichlet values and runs sparse Cholesky, LU or preconditioned CG; [`norms`] measures errors
//! against exact fields; [`crack_tip`] gives `G` and `K_I` of a crack tip by the θ method.

#![warn(missing_docs)]

mod assembly;
mod boundary;
mod diffusion;
mod dirichlet;
mod discretisation;
mod elasticity;
mod error;
mod fracture;
mod from_core;
mod material;
mod matrix;
mod pattern;
mod problem;
mod rigid;
mod solve;

pub mod norms;

pub use boundary::BoundarySamples;
pub use diffusion::{Diffusion, DiffusionSolution, ScalarCondition};
pub use dirichlet::{DirichletMethod, ON_NODE_TOLERANCE};
pub use discretisation::Discretisation;
pub use elasticity::{ElasticitySolution, LinearElasticity, VectorCondition};
pub use error::EllipticError;
pub use fracture::{
    crack_tip, effective_modulus, energy_release_rate, stress_intensity, CrackTip, ThetaField,
};
pub use material::{largest_principal_stress, voigt_pairs, Elasticity, Material};
pub use matrix::SymmetricMatrix;
pub use pattern::Pattern;
pub use problem::{solve, StaticProblem};
pub use solve::{solve_system, LinearSolver, LinearSystem, SolveReport, SolverOptions, SolverUsed};
