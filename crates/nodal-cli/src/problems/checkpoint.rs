//! `checkpoint.json`: everything a dynamics run needs to go on bit for bit — the state, the
//! energy accounts, the frame schedule and the history of the tables and probes. Written
//! atomically with every frame; `nodal run --restart DIR` reads it. Floats round-trip exactly
//! (serde_json's `float_roundtrip`).

use std::path::Path;

use anyhow::Context;
use nodal_core::Point;
use nodal_dynamics::{Energies, Probe, Saved, State, ZeroCrossings};
use serde::{Deserialize, Serialize};

use crate::io::atomic::write_atomic;

/// The file name in the output directory.
pub const CHECKPOINT: &str = "checkpoint.json";

/// The online state of one probe.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ProbeRecord {
    /// The followed particle.
    pub particle: usize,
    /// Extremes so far.
    pub max: f64,
    /// Extremes so far.
    pub min: f64,
    /// The last sample `(t, s)`.
    pub last: Option<(f64, f64)>,
    /// Upward zero crossings.
    pub upward: Vec<f64>,
    /// Downward zero crossings.
    pub downward: Vec<f64>,
}

impl ProbeRecord {
    /// The record of `probe`.
    pub fn of(probe: &Probe) -> Self {
        Self {
            particle: probe.particle,
            max: probe.max,
            min: probe.min,
            last: probe.crossings.last,
            upward: probe.crossings.upward.clone(),
            downward: probe.crossings.downward.clone(),
        }
    }

    /// Restores `probe` (same particle) from the record.
    pub fn restore(&self, probe: &mut Probe) {
        probe.max = self.max;
        probe.min = self.min;
        probe.crossings = ZeroCrossings {
            last: self.last,
            upward: self.upward.clone(),
            downward: self.downward.clone(),
        };
    }
}

/// The tables and balances accumulated over the steps.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct History {
    /// Rows of `energy.csv`.
    pub energy_rows: Vec<Vec<f64>>,
    /// Rows of `probes.csv`.
    pub probe_rows: Vec<Vec<f64>>,
    /// Rows of `reactions.csv`.
    #[serde(default)]
    pub reaction_rows: Vec<Vec<f64>>,
    /// `max_t |E(t) − E(0)|`.
    pub drift: f64,
    /// The largest of `|E(0)|` and `K + U + D` seen.
    pub scale: f64,
    /// A table row every `stride` steps.
    pub stride: u64,
}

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
    /// Index of the last scheduled frame written.
    pub frame: usize,
    /// The frames of the `.pvd`, `(time, file)`.
    pub series: Vec<(f64, String)>,
    /// Tables and balances.
    pub history: History,
    /// The probes' online state, in case order.
    pub probes: Vec<ProbeRecord>,
    /// The artificial viscosity's forces at this step, `D` numbers per particle (empty without
    /// one): they were computed with the half-step velocities, which the checkpoint does not
    /// keep, so a restart takes them from here.
    #[serde(default)]
    pub viscous_forces: Vec<f64>,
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
    /// The checkpoint of a run.
    #[allow(clippy::too_many_arguments)]
    pub fn new<const D: usize>(
        state: &State<D>,
        variables: Vec<f64>,
        energies: &Energies,
        initial_energy: f64,
        frame: usize,
        series: &[(f64, String)],
        history: &History,
        probes: &[Probe],
    ) -> Self {
        Self {
            dimension: D,
            step: state.step,
            time: state.time,
            positions: flatten(&state.positions),
            velocities: flatten(&state.velocities),
            variables,
            external_work: energies.external_work,
            dissipated: energies.dissipated,
            initial_energy,
            frame,
            series: series.to_vec(),
            history: history.clone(),
            probes: probes.iter().map(ProbeRecord::of).collect(),
            viscous_forces: Vec::new(),
        }
    }

    /// The checkpoint with the viscous forces of its step.
    pub fn with_viscous_forces<const D: usize>(mut self, forces: Option<&[Point<D>]>) -> Self {
        self.viscous_forces = forces.map(flatten).unwrap_or_default();
        self
    }

    /// The saved viscous forces, if the run had a viscosity and they are one per particle.
    pub fn viscous_forces<const D: usize>(&self) -> Option<Vec<Point<D>>> {
        (!self.viscous_forces.is_empty() && self.viscous_forces.len() == self.positions.len())
            .then(|| points(&self.viscous_forces))
    }

    /// The saved run (kinetic and stored energies are recomputed on resuming).
    pub fn saved<const D: usize>(&self) -> Saved<D> {
        Saved {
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
        }
    }

    /// Writes `directory/checkpoint.json` atomically.
    pub fn write(&self, directory: &Path) -> anyhow::Result<()> {
        let path = directory.join(CHECKPOINT);
        let text = serde_json::to_vec(self)?;
        write_atomic(&path, &text).with_context(|| format!("cannot write {}", path.display()))
    }

    /// Reads `directory/checkpoint.json`.
    pub fn read(directory: &Path) -> Result<Self, crate::error::InputError> {
        let path = directory.join(CHECKPOINT);
        let text = std::fs::read(&path).map_err(|e| {
            crate::error::InputError::file(&path, format!("cannot read the checkpoint: {e}"))
        })?;
        serde_json::from_slice(&text).map_err(|e| {
            crate::error::InputError::file(&path, format!("is not a nodal checkpoint: {e}"))
        })
    }
}
