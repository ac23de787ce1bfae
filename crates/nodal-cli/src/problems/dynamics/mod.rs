//! Problem `"dynamics"`: the case's settings become a [`nodal_dynamics::Problem`], whose
//! [`Run`] the library advances to `dynamics.end_time`; this module writes what the run tells
//! it (frames, checkpoints, tables) and turns its [`Report`] into the metrics of
//! `summary.json`.

mod bodies;
mod cadence;
mod checkpoint;
mod output;
mod problem;
mod reference;
mod resolution;

pub use checkpoint::{Checkpoint, CHECKPOINT};
pub use output::PROGRESS_TICKS;

use std::path::Path;
use std::time::Instant;

use nodal_core::discretise::{BoundaryChoice, DiscretisationSpec};
use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_dynamics::{Ending, Report, Run, RunError};

use super::{Evaluation, RunCloud};
use crate::case::settings_dynamics::DynamicsSettings;
use crate::case::{CaseFile, Settings};
use crate::error::{InputError, Interrupted};
use crate::io::plot::run_pictures::write_run_pictures;
use crate::io::resolved::write_resolved_case;
use crate::io::series::Series;
use crate::io::summary::Metrics;
use crate::progress::Progress;
use bodies::BodyLabels;
use cadence::Cadence;
use output::{install_interrupt_handler, Files};
use reference::ReferenceFacts;

/// What a dynamics run starts from: the reference cloud and how to discretise it.
pub struct Input<'a, const D: usize> {
    /// The reference cloud and what its operators are built from.
    pub on: RunCloud<'a, D>,
    /// The case (written to `case.resolved.toml` when the output directory is created).
    pub case: &'a CaseFile,
    /// Continue from `checkpoint.json` in the output directory.
    pub restart: bool,
    /// Refuse a run that needs more steps than this.
    pub max_steps: u64,
}

/// Runs the case from `input`, writing into `directory` (created with the run's output lock,
/// [`OutputLock`](crate::io::lock::OutputLock)), or continues it from
/// the checkpoint in `directory`.
pub fn run<const D: usize>(
    input: &Input<'_, D>,
    dynamics: &DynamicsSettings,
    settings: &Settings,
    directory: &Path,
    progress: &Progress,
) -> anyhow::Result<Evaluation>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let start = Instant::now();
    let SetUp {
        reference,
        mut run,
        saved_series,
        section,
        labels,
        ..
    } = set_up(input, dynamics, settings, directory, progress)?;
    let mut timings: Vec<(String, f64)> = reference
        .timings
        .iter()
        .map(|(s, t)| (s.to_string(), *t))
        .collect();
    let mut files = Files {
        directory,
        name: &settings.name,
        cloud: input.on.cloud,
        reference: &reference,
        flags: input.on.region_nodes,
        series: Series::new(directory, &settings.name),
        seconds: 0.0,
        progress,
        ticks: 0,
        cadence: Cadence::new(dynamics.checkpoint_every),
        tables_written: None,
    };
    match saved_series {
        Some(series) => files.resume_series(series)?,
        None => write_resolved_case(input.case, directory)?,
    }
    timings.push(("setup".into(), start.elapsed().as_secs_f64()));
    install_interrupt_handler(progress);
    let first_step = run.simulation.state.step;
    files.cadence.begin(first_step);
    let stepping = Instant::now();
    let ending = run.run_until(dynamics.end_time, &mut files);
    let stepping_seconds = stepping.elapsed().as_secs_f64() - files.seconds;
    match ending {
        Ok(Ending::Reached) => {
            files.write_tables(&run)?;
            let pictures = Instant::now();
            if let Err(e) = write_run_pictures(directory, &settings.name) {
                progress.warn(&format!(
                    "the run finished, but its pictures were not drawn: {e:#}"
                ));
            }
            files.seconds += pictures.elapsed().as_secs_f64();
        }
        Ok(Ending::Stopped) => return Err(interrupted(&mut files, &run)),
        Err(RunError::Observer(e)) => return Err(e),
        Err(RunError::Dynamics(e)) => {
            files.write_tables(&run)?;
            let last = files.series.frames().last().map_or("", |(_, f)| f.as_str());
            return Err(anyhow::anyhow!(
                "the run stopped: {e}. The last good frame is {last} in {}; energy.csv and probes.csv hold the history up to the failure",
                files.series.path().display()
            ));
        }
    }
    let report = run.report();
    if let Some(warning) = report.geometry_warning() {
        progress.warn(&warning);
    }
    let mut metrics = metrics(&report);
    let steps = run.simulation.state.step;
    metrics.insert(
        "particle_steps_per_second".into(),
        run.simulation.len() as f64 * (steps - first_step) as f64 / stepping_seconds,
    );
    metrics.insert("compat_error_l2".into(), reference.compat_error_l2);
    if let Some(iterations) = reference.correction.as_ref().and_then(|r| r.iterations) {
        metrics.insert("correction_iterations".into(), iterations as f64);
    }
    if let Some(across) = section {
        metrics.insert("thinnest_section_particles".into(), across);
    }
    labels.metrics(
        &mut metrics,
        &run,
        &reference.bodies,
        !dynamics.walls.is_empty(),
    );
    metrics.insert("nodes".into(), input.on.cloud.len() as f64);
    metrics.insert(
        "neighbours_mean".into(),
        reference.pair_count as f64 / input.on.cloud.len() as f64,
    );
    metrics.insert("wall_seconds".into(), start.elapsed().as_secs_f64());
    timings.push(("stepping".into(), stepping_seconds));
    timings.push(("output".into(), files.seconds));
    Ok(Evaluation {
        metrics,
        fields: Vec::new(),
        timings,
        pairs: reference.pair_count,
    })
}

/// The reference operators of a dynamics run: those of `[operators]` with
/// [`BoundaryChoice::Nodes`], the boundary vectors carried by the particles themselves (the
/// forces act on particles, not on boundary points).
pub fn operators(settings: &Settings) -> DiscretisationSpec {
    let mut operators = settings.discretisation_spec();
    operators.boundary = BoundaryChoice::Nodes;
    operators
}

/// A dynamics run set up, before its first step and before anything is written.
struct SetUp<const D: usize> {
    /// What is kept of the reference operators, which the run owns.
    reference: ReferenceFacts<D>,
    /// The run, at its start or at its checkpoint.
    run: Run<D>,
    /// With `--restart`, the frames the checkpoint lists.
    saved_series: Option<Vec<(f64, String)>>,
    /// The steps left to the end time.
    steps: f64,
    /// Particles across the thinnest free section.
    section: Option<f64>,
    /// The bodies.
    labels: BodyLabels,
}

/// Builds the operators and starts the run of `input` (or resumes it from the checkpoint in
/// `directory`), and refuses a run of more than `input.max_steps` steps: everything `run` checks
/// before its first step, writing nothing.
fn set_up<const D: usize>(
    input: &Input<'_, D>,
    dynamics: &DynamicsSettings,
    settings: &Settings,
    directory: &Path,
    progress: &Progress,
) -> anyhow::Result<SetUp<D>>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let (cloud, kernel) = (input.on.cloud, input.on.kernel);
    let problem = problem::problem::<D>(dynamics, input.on.region_nodes, cloud.len());
    let setup_error = |e| problem::setup_error(e, cloud.spacing, directory);
    problem.check(cloud).map_err(setup_error)?;
    let disc = input.on.discretise(&operators(settings))?;
    let reference = ReferenceFacts::of(&disc);
    let labels = BodyLabels::new(&problem, &disc.bodies);
    labels.warn_bonded(&disc.neighbours, kernel.support(), progress);
    let (run, saved_series) = if input.restart {
        let saved = read_checkpoint::<D>(directory, cloud.len())?;
        if problem.artificial_viscosity.is_some() && !saved.has_viscous_forces() {
            progress.warn(&format!(
                "{} holds no artificial-viscosity forces (its run had no \
                 dynamics.artificial_viscosity, or an older nodal wrote it): they are recomputed \
                 with the saved velocities, so the run will not equal an uninterrupted one bit \
                 for bit",
                directory.join(CHECKPOINT).display()
            ));
        }
        let rough = problem.walls.iter().any(|w| w.friction() > 0.0);
        if rough && saved.friction_forces.is_empty() {
            progress.warn(&format!(
                "{} holds no wall friction forces (its run had no friction, or an older nodal \
                 wrote it): they are recomputed, so the run will not equal an uninterrupted one \
                 bit for bit",
                directory.join(CHECKPOINT).display()
            ));
        }
        let run = problem
            .resume(cloud, disc, kernel, saved.resumed())
            .map_err(setup_error)?;
        (run, Some(saved.series))
    } else {
        let run = problem.start(cloud, disc, kernel).map_err(setup_error)?;
        (run, None)
    };
    let steps = announce_steps(&run, dynamics.end_time, input.max_steps, progress)?;
    let guidance =
        resolution::bending_guidance(settings.operators.gradient, settings.operators.volumes);
    let section = resolution::thinnest_free_section(&input.on, dynamics, &guidance, progress);
    Ok(SetUp {
        reference,
        run,
        saved_series,
        steps,
        section,
        labels,
    })
}

/// `nodal check` of a dynamics case: `set_up` (the operators, the conditions, the probes,
/// the step count), then the wall time the run will take from a few steps timed
/// (`cadence::wall_estimate`), with a warning beyond `LONG_RUN` seconds; nothing written.
///
/// # Errors
/// Those of `set_up`.
pub fn check<const D: usize>(
    input: &Input<'_, D>,
    dynamics: &DynamicsSettings,
    settings: &Settings,
    directory: &Path,
    progress: &Progress,
) -> anyhow::Result<()>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let SetUp { mut run, steps, .. } = set_up(input, dynamics, settings, directory, progress)?;
    if let Some((timed, wall)) = cadence::wall_estimate(&mut run, steps) {
        progress.info(&format!(
            "about {} of wall time at the rate of {timed} steps timed",
            cadence::duration(wall)
        ));
        if wall > LONG_RUN {
            progress.warn(&format!(
                "this run will take about {} ({steps:.3e} steps): the time step is set by the \
                 spacing and the wave speed (dynamics.cfl); a coarser cloud, a softer material or \
                 a shorter dynamics.end_time shortens it",
                cadence::duration(wall)
            ));
        }
    }
    Ok(())
}

/// The wall time, in seconds, beyond which `nodal check` warns that a run is long.
const LONG_RUN: f64 = 3600.0;

/// After Ctrl-C or SIGTERM: a frame of the step reached, the checkpoint and the tables, and the error
/// that says how to continue (or why saving failed).
fn interrupted<const D: usize>(files: &mut Files<'_, D>, run: &Run<D>) -> anyhow::Error {
    let state = &run.simulation.state;
    let file = files.interruption_file(state.step);
    let scheduled = files.series.frames().to_vec();
    let saved = files
        .write_frame(run, &file)
        .and_then(|()| files.write_checkpoint(run, &scheduled))
        .and_then(|()| files.write_tables(run));
    match saved {
        Err(e) => e,
        Ok(()) => Interrupted {
            message: format!(
                "interrupted at step {}, t = {:e}: wrote {file} and {CHECKPOINT}; continue with: nodal run --restart {}",
                state.step,
                state.time,
                files.directory.display()
            ),
        }
        .into(),
    }
}

/// The checkpoint in `directory`, refused (exit 2) unless it holds `nodes` particles in `D`D.
fn read_checkpoint<const D: usize>(directory: &Path, nodes: usize) -> anyhow::Result<Checkpoint> {
    let saved = Checkpoint::read(directory)?;
    if saved.dimension != D || saved.positions.len() != D * nodes {
        return Err(InputError::file(
            &directory.join(CHECKPOINT),
            format!(
                "holds {} particles in {}D; the case has {nodes} in {D}D",
                saved.positions.len() / saved.dimension.max(1),
                saved.dimension,
            ),
        )
        .into());
    }
    if saved.friction_forces.len() % D != 0 {
        return Err(InputError::file(
            &directory.join(CHECKPOINT),
            format!(
                "holds {} wall friction numbers, not {D} per force",
                saved.friction_forces.len()
            ),
        )
        .into());
    }
    Ok(saved)
}

/// Says how many steps of which time step `run` needs to reach `end_time` and returns that
/// count, or refuses it (exit 2, before anything is written) when that is more than `max_steps`.
fn announce_steps<const D: usize>(
    run: &Run<D>,
    end_time: f64,
    max_steps: u64,
    progress: &Progress,
) -> Result<f64, InputError> {
    let dt = run.simulation.time_step();
    let steps = ((end_time - run.simulation.state.time) / dt)
        .ceil()
        .max(0.0);
    if steps.is_nan() || steps > max_steps as f64 {
        return Err(InputError::key(
            "dynamics.end_time",
            format!(
                "is {end_time}: at the time step {dt:.3e} s (from dynamics.cfl, the spacing and \
                 the material's wave speed) the run needs about {steps:.3e} steps, more than \
                 --max-steps {max_steps}"
            ),
        ));
    }
    progress.info(&format!(
        "about {steps:.0} steps of {dt:.3e} s to t = {end_time}"
    ));
    Ok(steps)
}

/// The metrics of a run's [`Report`].
fn metrics<const D: usize>(report: &Report<D>) -> Metrics {
    let mut metrics = Metrics::new();
    let e = &report.energies;
    metrics.insert("energy_initial".into(), report.initial_energy);
    metrics.insert("energy_kinetic".into(), e.kinetic);
    metrics.insert("energy_stored".into(), e.stored);
    metrics.insert("external_work".into(), e.external_work);
    metrics.insert("energy_dissipated".into(), e.dissipated);
    if let Some(strain) = report.plastic_strain_max {
        metrics.insert("energy_plastic_work".into(), e.plastic_work);
        metrics.insert("plastic_strain_max".into(), strain);
    }
    metrics.insert("energy_drift_rel".into(), report.drift_relative);
    let axes = ["x", "y", "z"];
    for probe in &report.probes {
        let name = &probe.name;
        if let Some(p) = probe.period {
            metrics.insert(format!("probe_{name}_period"), p);
        }
        metrics.insert(format!("probe_{name}_max"), probe.max);
        metrics.insert(format!("probe_{name}_min"), probe.min);
        if let Some(last) = probe.last {
            metrics.insert(format!("probe_{name}_final"), last);
        }
        if let Some(x) = probe.last_coordinate {
            metrics.insert(format!("probe_{name}_final_coordinate"), x);
        }
        for (axis, x) in axes.iter().zip(&probe.position) {
            metrics.insert(format!("probe_{name}_position_{axis}"), *x);
        }
    }
    let steps = report.steps as f64;
    metrics.insert("steps".into(), steps);
    metrics.insert("end_time".into(), report.time);
    metrics.insert("time_step_mean".into(), report.time / steps);
    metrics.insert("wave_speed".into(), report.wave_speed);
    metrics.insert("min_spacing_ratio".into(), report.min_spacing_ratio);
    // An inverted stencil makes the mismatch infinite, which no JSON number holds: it is said
    // as `stencil_inverted = 1` instead.
    match report.geometry_mismatch_max {
        Some(m) if m.is_finite() => {
            metrics.insert("geometry_mismatch_max".into(), m);
        }
        Some(_) => {
            metrics.insert("stencil_inverted".into(), 1.0);
        }
        None => {}
    }
    if let Some(updates) = report.reference_updates {
        metrics.insert("reference_updates".into(), updates as f64);
    }
    for (k, force) in report.wall_forces.iter().enumerate() {
        for (axis, f) in axes.iter().zip(force.iter()) {
            metrics.insert(format!("wall_{k}_force_{axis}"), *f);
        }
    }
    if !report.wall_forces.is_empty() {
        metrics.insert("wall_penetration_max".into(), report.wall_penetration_max);
    }
    for (name, total) in &report.reactions {
        for (axis, r) in axes.iter().zip(total.iter()) {
            metrics.insert(format!("reaction_{name}_{axis}"), *r);
        }
    }
    metrics
}
