//! `checkpoint.json`: everything a dynamics run needs to go on bit for bit — the state, the
//! energy accounts, the frames written and the run's [`History`] and [`Probe`]s (the library's
//! types, serialised as they are). Written atomically with every frame; `nodal run --restart
//! DIR` reads it. Floats round-trip exactly (serde_json's `float_roundtrip`).

use std::path::Path;

use anyhow::Context;
use nodal_core::Point;
use nodal_dynamics::{Energies, History, Probe, Resumed, Run, Saved, State};
use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::io::atomic::write_atomic;

/// The file name in the output directory.
pub const CHECKPOINT: &str = "checkpoint.json";

/// A saved run.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Checkpoint {
    /// Space dimension.
    pub dimension: usize,
    /// Steps taken.
    pub step: u64,
    /// Time reached.
    pub time: f64,
    /// Positions, `D` numbers per particle.
    pub positions: Vec<f64>,
    /// Velocities, `D` numbers per particle.
    pub velocities: Vec<f64>,
    /// The formulation's history variables (the updated-Lagrangian `F_i` and those of the step
    /// before).
    #[serde(default)]
    pub variables: Vec<f64>,
    /// Work of the external forces and reactions.
    pub external_work: f64,
    /// Energy taken by damping.
    pub dissipated: f64,
    /// `E(0)`.
    pub initial_energy: f64,
    /// The scheduled frames written so far, `(time, file)` (not the frame of an interruption):
    /// the `.pvd` a restart continues.
    pub series: Vec<(f64, String)>,
    /// Tables and balances.
    pub history: History,
    /// The probes' state, in case order.
    pub probes: Vec<Probe>,
    /// The artificial viscosity's forces at this step, `D` numbers per particle (empty without
    /// one): they were computed with the half-step velocities, which the checkpoint does not
    /// keep, so a restart takes them from here.
    #[serde(default)]
    pub viscous_forces: Vec<f64>,
    /// The walls' friction forces at this step, `D` numbers per particle and wall (empty
    /// without friction), kept for the same reason.
    #[serde(default)]
    pub friction_forces: Vec<f64>,
}

fn flatten<const D: usize>(points: &[Point<D>]) -> Vec<f64> {
    points.iter().flat_map(|p| p.iter().copied()).collect()
}

fn points<const D: usize>(flat: &[f64]) -> Vec<Point<D>> {
    flat.chunks_exact(D)
        .map(Point::<D>::from_column_slice)
        .collect()
}

impl Checkpoint {
    /// The checkpoint of `run` now, whose frames are `series`.
    pub fn of<const D: usize>(run: &Run<D>, series: &[(f64, String)]) -> Self {
        let simulation = &run.simulation;
        let state = &simulation.state;
        Self {
            dimension: D,
            step: state.step,
            time: state.time,
            positions: flatten(&state.positions),
            velocities: flatten(&state.velocities),
            variables: simulation.formulation.state_variables(),
            external_work: simulation.energies.external_work,
            dissipated: simulation.energies.dissipated,
            initial_energy: simulation.initial_energy,
            series: series.to_vec(),
            history: run.history.clone(),
            probes: run.probes.clone(),
            viscous_forces: simulation.viscous_forces().map(flatten).unwrap_or_default(),
            friction_forces: simulation
                .friction_forces()
                .map(flatten)
                .unwrap_or_default(),
        }
    }

    /// Whether it holds the viscous forces of its step.
    pub fn has_viscous_forces(&self) -> bool {
        !self.viscous_forces.is_empty() && self.viscous_forces.len() == self.positions.len()
    }

    /// What [`nodal_dynamics::Problem::resume`] continues from (kinetic and stored energies are
    /// recomputed on resuming).
    pub fn resumed<const D: usize>(&self) -> Resumed<D> {
        Resumed {
            state: Saved {
                state: State {
                    positions: points(&self.positions),
                    velocities: points(&self.velocities),
                    time: self.time,
                    step: self.step,
                },
                variables: self.variables.clone(),
                energies: Energies {
                    external_work: self.external_work,
                    dissipated: self.dissipated,
                    ..Energies::default()
                },
                initial_energy: self.initial_energy,
            },
            history: self.history.clone(),
            probes: self.probes.clone(),
            viscous_forces: self
                .has_viscous_forces()
                .then(|| points(&self.viscous_forces)),
            friction_forces: (!self.friction_forces.is_empty())
                .then(|| points(&self.friction_forces)),
        }
    }

    /// Writes `directory/checkpoint.json` atomically.
    pub fn write(&self, directory: &Path) -> anyhow::Result<()> {
        let path = directory.join(CHECKPOINT);
        let text = serde_json::to_vec(self)?;
        write_atomic(&path, &text).with_context(|| format!("cannot write {}", path.display()))
    }

    /// Reads `directory/checkpoint.json`.
    pub fn read(directory: &Path) -> Result<Self, InputError> {
        let path = directory.join(CHECKPOINT);
        let text = std::fs::read(&path)
            .map_err(|e| InputError::file(&path, format!("cannot read the checkpoint: {e}")))?;
        serde_json::from_slice(&text)
            .map_err(|e| InputError::file(&path, format!("is not a nodal checkpoint: {e}")))
    }
}
