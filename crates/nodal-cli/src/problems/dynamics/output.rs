//! What a dynamics run writes: [`Files`], the [`Observer`] that writes a VTK frame and
//! `checkpoint.json` for every scheduled frame (and a checkpoint with the tables every
//! `dynamics.checkpoint_every`), advances the progress bar and stops on Ctrl-C or SIGTERM, and
//! the tables `energy.csv`, `probes.csv`, `reactions.csv`.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;
use std::time::Instant;

use anyhow::Context;
use nodal_core::cloud::PointCloud;
use nodal_dynamics::run::{energy_header, probe_header, reaction_header};
use nodal_dynamics::stress::{cauchy_stresses, jacobians, von_mises};
use nodal_dynamics::{Control, Observer, Run};

use super::cadence::Cadence;
use super::checkpoint::Checkpoint;
use super::reference::ReferenceFacts;
use crate::io::series::Series;
use crate::io::table::write_table;
use crate::io::vtk::{coordinates, write_frame, Field};
use crate::progress::Progress;

/// Ticks of the progress bar over the simulated time.
pub const PROGRESS_TICKS: u64 = 200;

/// Set by Ctrl-C (SIGINT), SIGTERM or SIGHUP: the run finishes its step, writes a frame and a
/// checkpoint, and stops.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the handler of SIGINT, SIGTERM and SIGHUP once per process.
pub fn install_interrupt_handler(progress: &Progress) {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        if let Err(e) = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst)) {
            progress.warn(&format!(
                "Ctrl-C and SIGTERM will not save a checkpoint: {e}"
            ));
        }
    });
}

/// The output of one dynamics run in its directory.
pub struct Files<'a, const D: usize> {
    /// The output directory.
    pub directory: &'a Path,
    /// The case name (file names, the `.pvd`).
    pub name: &'a str,
    /// The reference cloud.
    pub cloud: &'a PointCloud<D>,
    /// What is kept of its reference operators.
    pub reference: &'a ReferenceFacts<D>,
    /// Region flags per node.
    pub flags: &'a [(String, Vec<u8>)],
    /// The frames written.
    pub series: Series,
    /// Seconds spent writing.
    pub seconds: f64,
    /// The progress bar.
    pub progress: &'a Progress,
    /// Ticks shown.
    pub ticks: u64,
    /// The checkpoints between frames and the wall-time estimate.
    pub cadence: Cadence,
    /// When the tables were last written at a frame (`None` before the first frame).
    pub tables_written: Option<Instant>,
}

impl<const D: usize> Files<'_, D> {
    /// The file of the next scheduled frame: numbered by its place in the series, so that a
    /// restart with another schedule goes on after the frames already written.
    pub fn next_frame_file(&self) -> String {
        format!("{}_{:04}.vtp", self.name, self.series.frames().len())
    }

    /// The file of the frame of an interruption at `step` (in the `.pvd` until the run goes on).
    pub fn interruption_file(&self, step: u64) -> String {
        format!("{}_step{step}.vtp", self.name)
    }

    /// Continues the scheduled frames `saved` of a checkpoint: the `.pvd` lists exactly them
    /// again, and the frames of earlier interruptions, which it no longer lists, are removed.
    ///
    /// # Errors
    /// When the `.pvd` cannot be written or an interruption frame cannot be removed.
    pub fn resume_series(&mut self, saved: Vec<(f64, String)>) -> anyhow::Result<()> {
        self.series = Series::resume(self.directory, self.name, saved);
        self.series
            .write()
            .with_context(|| format!("cannot write {}", self.series.path().display()))?;
        let prefix = format!("{}_step", self.name);
        for entry in std::fs::read_dir(self.directory)
            .with_context(|| format!("cannot read {}", self.directory.display()))?
        {
            let path = entry?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            let listed = self.series.frames().iter().any(|(_, f)| f == name);
            if name.starts_with(&prefix) && name.ends_with(".vtp") && !listed {
                std::fs::remove_file(&path)
                    .with_context(|| format!("cannot remove {}", path.display()))?;
            }
        }
        Ok(())
    }

    /// Writes the frame of `run` now as `file` and adds it to the series.
    pub fn write_frame(&mut self, run: &Run<D>, file: &str) -> anyhow::Result<()> {
        let clock = Instant::now();
        write_frame(
            &self.directory.join(file),
            self.name,
            coordinates(&run.simulation.state.positions),
            frame_fields(run, self.cloud, self.reference, self.flags),
        )?;
        self.series
            .push(run.simulation.state.time, file)
            .with_context(|| format!("cannot write {}", self.series.path().display()))?;
        self.seconds += clock.elapsed().as_secs_f64();
        Ok(())
    }

    /// Writes `checkpoint.json` for `run` now, whose scheduled frames are `scheduled`.
    pub fn write_checkpoint(
        &self,
        run: &Run<D>,
        scheduled: &[(f64, String)],
    ) -> anyhow::Result<()> {
        Checkpoint::of(run, scheduled).write(self.directory)
    }

    /// `energy.csv`, `probes.csv` (with probes) and `reactions.csv` (with reaction sets).
    pub fn write_tables(&self, run: &Run<D>) -> anyhow::Result<()> {
        let (history, directory) = (&run.history, self.directory);
        write_table(
            &directory.join("energy.csv"),
            &energy_header(),
            &history.energy_rows,
        )?;
        if !run.probes.is_empty() {
            write_table(
                &directory.join("probes.csv"),
                &probe_header(&run.probes, D),
                &history.probe_rows,
            )?;
        }
        if !run.reaction_sets.is_empty() && !history.reaction_rows.is_empty() {
            write_table(
                &directory.join("reactions.csv"),
                &reaction_header(&run.reaction_sets, D),
                &history.reaction_rows,
            )?;
        }
        Ok(())
    }
}

/// The shortest wall time, in seconds, between two writes of the tables at frames.
const TABLE_INTERVAL: f64 = 1.0;

impl<const D: usize> Observer<D> for Files<'_, D> {
    type Error = anyhow::Error;

    /// Writes the frame and a checkpoint, and the tables as they have grown: at the first
    /// frame, then at a frame at most once per [`TABLE_INTERVAL`] of wall time (a table is
    /// rewritten whole, so many frames close together would rewrite it many times).
    fn frame(&mut self, run: &Run<D>, _frame: usize) -> anyhow::Result<()> {
        let file = self.next_frame_file();
        self.write_frame(run, &file)?;
        self.write_checkpoint(run, self.series.frames())?;
        self.cadence.checkpoint_written(run.simulation.state.step);
        if self
            .tables_written
            .is_none_or(|t| t.elapsed().as_secs_f64() >= TABLE_INTERVAL)
        {
            self.write_tables(run)?;
            self.tables_written = Some(Instant::now());
        }
        Ok(())
    }

    fn step(&mut self, run: &Run<D>) -> anyhow::Result<Control> {
        if INTERRUPTED.load(Ordering::SeqCst) {
            return Ok(Control::Stop);
        }
        let state = &run.simulation.state;
        if self.cadence.checkpoint_due(state.step) {
            let clock = Instant::now();
            self.write_checkpoint(run, self.series.frames())?;
            self.write_tables(run)?;
            self.seconds += clock.elapsed().as_secs_f64();
        }
        let remaining = (run.schedule.end_time - state.time) / run.simulation.time_step();
        if let Some(estimate) = self.cadence.estimate(state.step, remaining) {
            self.progress.info(&estimate);
        }
        let fraction = state.time / run.schedule.end_time;
        let tick = (fraction * PROGRESS_TICKS as f64) as u64;
        while self.ticks < tick.min(PROGRESS_TICKS) {
            self.progress.advance();
            self.ticks += 1;
        }
        Ok(Control::Continue)
    }
}

/// The point arrays of a frame: those of every problem (`node_id`, reference `volume`,
/// `neighbour_count` of the reference stencils, `boundary`), then the motion and the stresses.
fn frame_fields<const D: usize>(
    run: &Run<D>,
    cloud: &PointCloud<D>,
    reference: &ReferenceFacts<D>,
    flags: &[(String, Vec<u8>)],
) -> Vec<Field> {
    let simulation = &run.simulation;
    let stresses = cauchy_stresses(
        simulation.formulation.materials(),
        simulation.deformation(),
        simulation.plastic_states(),
    );
    let component = |a: usize, b: usize| stresses.iter().map(|s| s[(a, b)]).collect::<Vec<_>>();
    let mut fields = crate::problems::node_fields(
        cloud,
        reference.neighbour_counts.clone(),
        simulation.formulation.reference_volumes().to_vec(),
    );
    fields.extend([
        Field::vector("displacement", &simulation.displacements()),
        Field::vector("velocity", &simulation.state.velocities),
        Field::scalar("stress_xx", component(0, 0)),
        Field::scalar("stress_yy", component(1, 1)),
        Field::scalar("stress_zz", component(2, 2)),
        Field::scalar("stress_xy", component(0, 1)),
        Field::scalar("von_mises", stresses.iter().map(von_mises).collect()),
        Field::scalar("jacobian", jacobians(simulation.deformation())),
        Field::vector("dual_one", &reference.dual_one),
    ]);
    if let Some(current) = simulation.formulation.current_dual_one() {
        fields.push(Field::vector("dual_one_current", &current));
    }
    if let Some(states) = simulation.plastic_states() {
        let strain = states.iter().map(|s| s.plastic_strain).collect();
        fields.push(Field::scalar("plastic_strain", strain));
    }
    if D == 3 {
        fields.push(Field::scalar("stress_yz", component(1, 2)));
        fields.push(Field::scalar("stress_xz", component(0, 2)));
    }
    for (name, f) in flags {
        fields.push(Field::flag(&format!("region_{name}"), f.clone()));
    }
    fields
}
