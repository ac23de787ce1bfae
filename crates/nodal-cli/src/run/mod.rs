//! The driver: case file → geometry → cloud → neighbours → problem → output, in three stages
//! every problem goes through: `prepare` (everything the user supplied is checked and every
//! run's cloud is built before the first file is written, so bad input never leaves a partial
//! output), then the problem's run — a series of static runs (`statics`) or a dynamics run
//! (`dynamics`) — and its output.

mod dynamics;
pub mod memory;
mod parameter;
mod prepare;
mod statics;

use std::path::{Path, PathBuf};
use std::time::Instant;

use nodal_core::volume::{Dim, VoronoiCellsIn};

use crate::case::ProblemSettings;
use crate::case::{load_case, CaseFile, Override, Settings};
use crate::error::InputError;
use crate::io::lock::OutputLock;
use crate::io::summary::{Metrics, Study, Summary};
use crate::progress::{Progress, Verbosity};

/// Default of `--max-nodes`.
pub const DEFAULT_MAX_NODES: usize = 20_000_000;

/// Default of `--max-steps`: the shipped plate (1300 particles) steps about 4 000 times a second
/// on two cores (83 000 steps in 21 s, README), so this is about three days of it; the longest
/// shipped case takes about 1e5 steps.
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000_000;

/// What to run and how.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The case file.
    pub case: PathBuf,
    /// `--set` overrides, in order.
    pub overrides: Vec<Override>,
    /// `--out`: replaces `output.directory`.
    pub out: Option<PathBuf>,
    /// `--max-nodes`: refuse runs whose estimated node count exceeds it.
    pub max_nodes: usize,
    /// `--max-memory`: refuse a case whose memory (bounded from below before its clouds are
    /// built, [`memory`]) exceeds it; `None`: the machine's available memory.
    pub max_memory: Option<u64>,
    /// `--max-steps`: refuse a dynamics run whose step count (estimated from its time step
    /// before the first step) exceeds it.
    pub max_steps: u64,
    /// `false` for `nodal check`: validate, build the clouds, write nothing.
    pub write: bool,
    /// `--restart DIR`: continue the dynamics run saved in `DIR` (the case is
    /// `DIR/case.resolved.toml`, the output goes on in `DIR`).
    pub restart: Option<PathBuf>,
    /// How much to say.
    pub verbosity: Verbosity,
}

/// What a run produced.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The summary (also written to `summary.json` by `run`).
    pub summary: Summary,
    /// The output directory (`None` for `check`).
    pub directory: Option<PathBuf>,
}

/// Runs (or checks) a case.
pub fn execute(options: &RunOptions) -> anyhow::Result<Outcome> {
    let case = load_case(&options.case, &options.overrides)?;
    if let Some(outcome) = parameter::execute(options, &case) {
        return outcome;
    }
    let mut settings = Settings::from_case(&case, &options.case)?;
    settings.factor_memory = memory::factor_limit(options.max_memory);
    if let Some(out) = &options.out {
        settings.output = out.clone();
    }
    if let Some(directory) = &options.restart {
        if !matches!(settings.problem, ProblemSettings::Dynamics(_)) {
            return Err(InputError::file(
                &options.case,
                "--restart continues a \"dynamics\" run; this case is not one",
            )
            .into());
        }
        settings.output = directory.clone();
    }
    execute_case(&case, &settings, options)
}

/// Runs (or checks) `case`, validated as `settings`.
fn execute_case(
    case: &CaseFile,
    settings: &Settings,
    options: &RunOptions,
) -> anyhow::Result<Outcome> {
    match settings.dimension {
        2 => execute_in::<2>(case, settings, options),
        _ => execute_in::<3>(case, settings, options),
    }
}

/// What every stage of a run reads: the case, its settings, the options and the progress bar.
struct Job<'a> {
    case: &'a CaseFile,
    settings: &'a Settings,
    options: &'a RunOptions,
    progress: Progress,
    start: Instant,
}

impl Job<'_> {
    /// The summary of a run on `nodes` nodes at spacing `spacing`.
    fn summary(
        &self,
        nodes: usize,
        spacing: f64,
        metrics: Metrics,
        study: Option<Study>,
        timings: Metrics,
    ) -> Summary {
        let (case, settings) = (self.case, self.settings);
        Summary {
            program: "nodal",
            version: env!("CARGO_PKG_VERSION"),
            case: settings.name.clone(),
            description: case.case.description.clone(),
            problem: settings.problem.name().to_string(),
            dimension: settings.dimension,
            nodes,
            spacing,
            threads: rayon::current_num_threads(),
            metrics,
            study,
            timings,
        }
    }
}

fn execute_in<const D: usize>(
    case: &CaseFile,
    settings: &Settings,
    options: &RunOptions,
) -> anyhow::Result<Outcome>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let runs = settings.spacings.len() as u64;
    let job = Job {
        case,
        settings,
        options,
        progress: Progress::new(
            if options.write { 4 * runs } else { runs },
            options.verbosity,
        ),
        start: Instant::now(),
    };
    for w in &settings.warnings {
        job.progress.warn(w);
    }
    let prepared = prepare::prepare::<D>(&job)?;
    if !options.write {
        match &settings.problem {
            ProblemSettings::Dynamics(dynamics) => dynamics::check(&job, dynamics, &prepared)?,
            _ => statics::check(&job, &prepared)?,
        }
        return Ok(prepared.check(&job));
    }
    let _lock = OutputLock::acquire(&settings.output, options.restart.is_none())?;
    match &settings.problem {
        ProblemSettings::Dynamics(dynamics) => dynamics::run(&job, dynamics, &prepared),
        _ => statics::run(&job, &prepared),
    }
}

/// Adds the time since `clock` to `timings[stage]` and restarts the clock.
fn lap(timings: &mut Metrics, stage: &str, clock: &mut Instant) {
    *timings.entry(stage.to_string()).or_insert(0.0) += clock.elapsed().as_secs_f64();
    *clock = Instant::now();
}

/// Path helper for tests and tools: the `summary.json` of an output directory.
pub fn summary_path(directory: &Path) -> PathBuf {
    directory.join("summary.json")
}
