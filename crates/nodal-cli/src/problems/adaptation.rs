//! `[adapt]`: the stage between the cloud and the problem. The nodes move by the
//! uniform-pressure flow of the case's operators ([`nodal_core::adapt::adapt`]); the problem then
//! runs on the adapted cloud, and the run directory gets `adapt.csv` (the history) and
//! `adapted_cloud.csv` (the cloud, readable as `cloud.layout = "file"`).

use std::path::Path;
use std::time::Instant;

use nodal_core::adapt::{adapt, AdaptError, AdaptRecord, AdaptSpec, StopReason};
use nodal_core::cloud::{NodeKind, PointCloud};
use nodal_core::discretise::DiscretisationSpec;
use nodal_core::volume::{Dim, VoronoiCellsIn};

use super::RunCloud;
use crate::io::summary::Metrics;
use crate::io::table::write_table;
use crate::progress::Progress;

/// The file of the adapted cloud in a run directory.
pub const CLOUD_FILE: &str = "adapted_cloud.csv";

/// The file of the history in a run directory.
pub const HISTORY_FILE: &str = "adapt.csv";

/// Iterations between two progress messages.
const REPORT_EVERY: usize = 10;

/// An adapted cloud with its history.
#[derive(Clone, Debug)]
pub struct AdaptedCloud<const D: usize> {
    /// The cloud after the flow.
    pub cloud: PointCloud<D>,
    /// One record per accepted iteration, the initial cloud first.
    pub history: Vec<AdaptRecord>,
    /// `adapt_iterations`, `adapt_trials`, `adapt_compat_error_l2` (the classical operators on
    /// the adapted cloud), `adapt_move_max` (`max_i |x_i − x_i⁰| / h_i`), `adapt_seconds`.
    pub metrics: Metrics,
    /// Wall-clock seconds of the flow.
    pub seconds: f64,
}

impl<const D: usize> AdaptedCloud<D> {
    /// Sets `compat_error_l2_initial` and `compat_error_max_initial` to the classical operators
    /// of the cloud *before* adaptation (the problem reports them before its correction, on the
    /// adapted cloud), and adds the adaptation's own metrics.
    pub fn report_into(&self, metrics: &mut Metrics) {
        let first = self.history[0].compatibility;
        metrics.insert("compat_error_l2_initial".into(), first.l2);
        metrics.insert("compat_error_max_initial".into(), first.max);
        metrics.extend(self.metrics.iter().map(|(k, v)| (k.clone(), *v)));
    }

    /// Writes [`HISTORY_FILE`] (`iteration, compat_error_l2, compat_error_max, largest_move`
    /// over `h`, `step`) and [`CLOUD_FILE`] (`x, y[, z], boundary`, the coordinates in
    /// shortest round-trip form, so the file reads back as the same cloud) into `directory`.
    pub fn write(&self, directory: &Path) -> anyhow::Result<()> {
        let header: Vec<String> = [
            "iteration",
            "compat_error_l2",
            "compat_error_max",
            "largest_move",
            "step",
        ]
        .map(String::from)
        .to_vec();
        let rows: Vec<Vec<f64>> = self
            .history
            .iter()
            .map(|r| {
                vec![
                    r.iteration as f64,
                    r.compatibility.l2,
                    r.compatibility.max,
                    r.largest_move,
                    r.step,
                ]
            })
            .collect();
        write_table(&directory.join(HISTORY_FILE), &header, &rows)?;
        let header: Vec<String> = ["x", "y", "z"][..D]
            .iter()
            .chain(&["boundary"])
            .map(|s| s.to_string())
            .collect();
        let rows: Vec<Vec<f64>> = self
            .cloud
            .points
            .iter()
            .zip(&self.cloud.kinds)
            .map(|(x, kind)| {
                let flag = f64::from(u8::from(*kind == NodeKind::Boundary));
                x.iter().copied().chain([flag]).collect()
            })
            .collect();
        write_table(&directory.join(CLOUD_FILE), &header, &rows)
    }
}

/// Runs the flow of `parameters` on the cloud of `on` with the operators `spec` of the problem
/// (its lattice, kernel and domain as for the problem; its regions are not used), reporting
/// progress every few iterations.
pub fn adapt_cloud<const D: usize>(
    on: &RunCloud<'_, D>,
    spec: &DiscretisationSpec,
    parameters: &AdaptSpec,
    progress: &Progress,
    label: &str,
) -> anyhow::Result<AdaptedCloud<D>>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let start = Instant::now();
    let (cloud, lattice) = (on.cloud, on.spec);
    let a = adapt(
        cloud,
        lattice,
        on.kernel,
        on.domain,
        spec,
        parameters,
        |r| {
            if r.iteration % REPORT_EVERY == 0 {
                progress.stage(&format!(
                    "{label}: adapt, iteration {}: ‖∇*1‖_L2 = {:.4}",
                    r.iteration, r.compatibility.l2
                ));
            }
        },
    )
    .map_err(|e| match &e {
        // The case's own cloud, before any move: its faults are the case's.
        AdaptError::Discretise {
            iteration: 0,
            source,
        } => super::input_fault(source, cloud, lattice.is_some())
            .map_or_else(|| e.into(), Into::into),
        _ => anyhow::Error::from(e),
    })?;
    let seconds = start.elapsed().as_secs_f64();
    let last = a.history[a.history.len() - 1].compatibility;
    let moved = (0..cloud.len())
        .map(|i| (a.cloud.points[i] - cloud.points[i]).norm() / cloud.spacing_of(i))
        .fold(0.0, f64::max);
    let stop = match a.stop {
        StopReason::Target => "target reached",
        StopReason::IterationLimit => "iteration limit",
        StopReason::Stalled => "stalled: no smaller step lowers the defect",
    };
    progress.info(&format!(
        "{label}: adapt: ‖∇*1‖_L2 {:.4} → {:.4} in {} iterations ({} trials, {stop}, {seconds:.2} s)",
        a.history[0].compatibility.l2,
        last.l2,
        a.iterations(),
        a.trials,
    ));
    let mut metrics = Metrics::new();
    metrics.insert("adapt_iterations".into(), a.iterations() as f64);
    metrics.insert("adapt_trials".into(), a.trials as f64);
    metrics.insert("adapt_compat_error_l2".into(), last.l2);
    metrics.insert("adapt_move_max".into(), moved);
    metrics.insert("adapt_seconds".into(), seconds);
    Ok(AdaptedCloud {
        cloud: a.cloud,
        history: a.history,
        metrics,
        seconds,
    })
}
