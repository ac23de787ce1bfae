//! [`History`]: the energy monitor and the tables of a run — the largest drift of the energy
//! balance, and rows of energies, probe readings and reactions every `stride` steps.

use crate::probe::{stress_components, Probe};
use crate::simulation::Simulation;

/// Rows of the tables, at most (the balances use every step).
pub const TABLE_ROWS: f64 = 5000.0;

/// The tables and balances accumulated over the steps.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct History {
    /// Rows of the energy table ([`energy_header`]).
    pub energy_rows: Vec<Vec<f64>>,
    /// Rows of the probe table ([`probe_header`]).
    pub probe_rows: Vec<Vec<f64>>,
    /// Rows of the reaction table ([`reaction_header`]).
    #[cfg_attr(feature = "serde", serde(default))]
    pub reaction_rows: Vec<Vec<f64>>,
    /// `max_t |E(t) − E(0)|`.
    pub drift: f64,
    /// The largest of `|E(0)|` and `K + U + D` seen.
    pub scale: f64,
    /// A table row every `stride` steps.
    pub stride: u64,
    /// The largest [`Formulation::geometry_mismatch`](crate::Formulation::geometry_mismatch)
    /// at the table rows so far (`None` for a formulation whose `F` is measured on the cloud).
    #[cfg_attr(feature = "serde", serde(default))]
    pub geometry_mismatch: Option<f64>,
    /// The largest overlap of a particle with a wall over every step so far.
    #[cfg_attr(feature = "serde", serde(default))]
    pub wall_overlap: f64,
}

impl History {
    /// An empty history with a row every `stride` steps.
    pub fn with_stride(stride: u64) -> Self {
        Self {
            stride,
            ..Self::default()
        }
    }

    /// The stride that keeps a run to `end_time` with steps of `dt` within [`TABLE_ROWS`] rows.
    pub fn stride_for(end_time: f64, dt: f64) -> u64 {
        ((end_time / dt) / TABLE_ROWS).ceil().max(1.0) as u64
    }

    /// `max_t |E(t) − E(0)| / max_t max(|E(0)|, K + U + D)`, 0 when that scale is 0.
    pub fn drift_relative(&self) -> f64 {
        if self.scale > 0.0 {
            self.drift / self.scale
        } else {
            0.0
        }
    }

    /// Adds the current step to the balances and probes, and to the tables when `row`;
    /// `reactions` the total reaction of each reaction set.
    pub fn record<const D: usize>(
        &mut self,
        simulation: &Simulation<D>,
        probes: &mut [Probe],
        reactions: Option<Vec<nodal_core::Point<D>>>,
        row: bool,
    ) {
        let e = &simulation.energies;
        let t = simulation.state.time;
        self.drift = self
            .drift
            .max((e.total() - simulation.initial_energy).abs());
        self.scale = self
            .scale
            .max(simulation.initial_energy.abs())
            .max(e.kinetic + e.stored + e.dissipated + e.plastic_work);
        self.wall_overlap = self.wall_overlap.max(simulation.wall_overlap());
        let width = 1 + probe_columns(D) * probes.len();
        let mut probe_row = row.then(|| Vec::with_capacity(width));
        if let Some(r) = &mut probe_row {
            r.push(t);
        }
        for probe in probes.iter_mut() {
            probe.record(simulation);
            if let Some(r) = &mut probe_row {
                r.extend(probe.read(simulation).values());
            }
        }
        if let Some(probe_row) = probe_row {
            let mismatch = simulation
                .formulation
                .geometry_mismatch(&simulation.state.positions);
            if let Some(m) = mismatch {
                self.geometry_mismatch = Some(self.geometry_mismatch.map_or(m, |g| g.max(m)));
            }
            self.energy_rows.push(vec![
                simulation.state.step as f64,
                t,
                e.kinetic,
                e.stored,
                e.external_work,
                e.dissipated,
                e.plastic_work,
                e.total(),
            ]);
            self.probe_rows.push(probe_row);
            if let Some(totals) = reactions {
                self.reaction_rows.push(
                    std::iter::once(t)
                        .chain(totals.iter().flat_map(|r| r.iter().copied()))
                        .collect(),
                );
            }
        }
    }
}

/// The columns of [`History::energy_rows`].
pub fn energy_header() -> Vec<String> {
    [
        "step",
        "time",
        "kinetic",
        "stored",
        "external_work",
        "dissipated",
        "plastic_work",
        "total",
    ]
    .map(String::from)
    .to_vec()
}

/// The columns of [`History::probe_rows`]: `time`, then per probe `<name>_u<axis>…`,
/// `<name>_v<axis>…`, `<name>_stress_<xx…>` ([`stress_components`]), `<name>_von_mises` and
/// `<name>_jacobian`.
pub fn probe_header(probes: &[Probe], dimension: usize) -> Vec<String> {
    let mut header = vec!["time".to_string()];
    for p in probes {
        for q in ["u", "v"] {
            for axis in ["x", "y", "z"].iter().take(dimension) {
                header.push(format!("{}_{q}{axis}", p.name));
            }
        }
        for (_, _, c) in stress_components(dimension) {
            header.push(format!("{}_stress_{c}", p.name));
        }
        header.push(format!("{}_von_mises", p.name));
        header.push(format!("{}_jacobian", p.name));
    }
    header
}

/// Columns per probe: `u` and `v` (`D` each), the stress components, von Mises and `J`.
fn probe_columns(dimension: usize) -> usize {
    2 * dimension + stress_components(dimension).len() + 2
}

/// The columns of [`History::reaction_rows`]: `time`, then `reaction_<set>_<axis>…`.
pub fn reaction_header(sets: &[(String, Vec<usize>)], dimension: usize) -> Vec<String> {
    let mut header = vec!["time".to_string()];
    for (name, _) in sets {
        for axis in ["x", "y", "z"].iter().take(dimension) {
            header.push(format!("reaction_{name}_{axis}"));
        }
    }
    header
}
