//! [`DynamicsError`]: why a run stopped.

use nodal_core::Point;
use thiserror::Error;

/// A run that went wrong, with the particle, where and when.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum DynamicsError {
    /// A position or velocity is not finite.
    #[error("particle {particle} has a non-finite {what} at step {step}, t = {time:e} (it was at {position:?} the step before)")]
    NonFinite {
        /// The lowest such particle.
        particle: usize,
        /// `"position"` or `"velocity"`.
        what: &'static str,
        /// Its last finite position.
        position: Vec<f64>,
        /// The step that failed.
        step: u64,
        /// Time at the start of that step.
        time: f64,
    },
    /// The mechanical energy exceeded its bound.
    #[error("the energy exploded at step {step}, t = {time:e}: kinetic + stored = {energy:e} > {limit:e}; particle {particle}, the fastest, is at {position:?}")]
    EnergyBlowUp {
        /// Kinetic plus stored energy.
        energy: f64,
        /// The bound it crossed.
        limit: f64,
        /// The fastest particle.
        particle: usize,
        /// Its position.
        position: Vec<f64>,
        /// The step.
        step: u64,
        /// Time after the step.
        time: f64,
    },
    /// A particle left the bounds of the run.
    #[error(
        "particle {particle} left the bounds at step {step}, t = {time:e}: it is at {position:?}"
    )]
    Escaped {
        /// The lowest such particle.
        particle: usize,
        /// Its position.
        position: Vec<f64>,
        /// The step.
        step: u64,
        /// Time after the step.
        time: f64,
    },
    /// The deformation gradient of a particle is inverted (`det F ≤ 0`).
    #[error("particle {particle} is inverted (det F = {determinant:e}) at step {step}, t = {time:e}, at {position:?}")]
    Inverted {
        /// The lowest such particle.
        particle: usize,
        /// `det F`.
        determinant: f64,
        /// Its position.
        position: Vec<f64>,
        /// The step.
        step: u64,
        /// Time after the step.
        time: f64,
    },
}

pub(crate) fn coordinates<const D: usize>(p: &Point<D>) -> Vec<f64> {
    p.iter().copied().collect()
}
