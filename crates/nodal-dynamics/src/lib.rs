//! `nodal-dynamics`: explicit dynamics of elastic solids in large deformation with nodal
//! integration (`docs/theory.md` §6).
//!
//! The pipeline continues the one of `nodal-core`. A [`Formulation`] turns motion into internal
//! forces: [`TotalLagrangian`] (a cloud's operators in the reference configuration make a
//! [`Body`]; [`Forces`] evaluates `F_i = I + ∇_i u`, the stresses of a [`Material`] and the
//! forces as the exact negative gradient of the discrete energy) or [`UpdatedLagrangian`]
//! (operators of the current configuration, `F` integrated, the uniform pressure).
//! [`Simulation`] advances positions and velocities with velocity Verlet under [`Loads`], watches
//! for blow-ups and keeps the energy balance; [`Probe`] follows particles.

#![warn(missing_docs)]

pub mod body;
pub mod contact;
pub mod forces;
pub mod formulation;
pub mod material;
pub mod materials;
pub mod plastic_history;
pub mod plasticity;
pub mod tensor;
pub mod updated;
pub mod updated_reference;

pub use body::Body;
pub use contact::Contact;
pub use forces::Forces;
pub use formulation::{Formulation, TotalLagrangian};
pub use material::{cauchy_stress, Material, MaterialModel, Tensor};
pub use materials::Materials;
pub use plastic_history::PlasticHistory;
pub use plasticity::{Hardening, PlasticState, J2};
pub mod error;
pub mod loads;
pub mod modes;
pub mod probe;
pub mod problem;
pub mod reference;
pub mod run;
pub mod simulation;
pub mod stability;
pub mod stress;
pub mod viscosity;
pub mod walls;

pub use error::DynamicsError;
pub use loads::{Loads, PrescribedVelocity, TimeFunction};
pub use modes::cantilever_bending;
pub use probe::{Probe, Quantity, ZeroCrossings};
pub use problem::{
    Action, Condition, ContactScale, FormulationChoice, InitialVelocity, NodeSet, Numerics, Part,
    ProbeSpec, Problem, Resumed, SetupError,
};
pub use run::{
    Control, Ending, History, Observer, Quiet, Report, Run, RunError, Schedule,
    GEOMETRY_MISMATCH_LIMIT,
};
pub use simulation::{Energies, Saved, Settings, Simulation, State};
pub use updated::{UpdatedLagrangian, UpdatedOptions};
pub use updated_reference::{UpdatedReference, UpdatedReferenceOptions};
pub use viscosity::{ArtificialViscosity, ViscosityCoefficients};
pub use walls::Wall;
