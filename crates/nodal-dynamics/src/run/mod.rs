//! [`Run`]: a [`Simulation`] with its probes, energy monitor and frame schedule, advanced by
//! [`Run::run_until`], which tells an [`Observer`] of every step and every scheduled frame.
//!
//! The run owns everything that decides the answer; the observer decides only what to do with
//! it (write frames, checkpoints, a progress bar) and may stop the run after a step.

mod history;
mod report;

pub use history::{energy_header, probe_header, reaction_header, History, TABLE_ROWS};
pub use report::{BodyMotion, ProbeFigures, Report, GEOMETRY_MISMATCH_LIMIT};

use nodal_core::Point;
use thiserror::Error;

use crate::error::DynamicsError;
use crate::probe::Probe;
use crate::simulation::Simulation;

/// The frame schedule: frame `k` at the first step with `t ≥ k T / n`, `k = 0 … n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// `T`, the end time.
    pub end_time: f64,
    /// `n`, the number of frames after the initial one.
    pub frames: usize,
}

impl Schedule {
    /// The index of the last frame due at time `t`.
    pub fn due(&self, t: f64) -> usize {
        (t / self.end_time * self.frames as f64 + 1e-9).floor() as usize
    }
}

/// What an observer tells the run after a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop after this step (an interruption: the run can be resumed).
    Stop,
}

/// How [`Run::run_until`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ending {
    /// The end time was reached.
    Reached,
    /// The observer stopped the run.
    Stopped,
}

/// Why [`Run::run_until`] failed.
#[derive(Debug, Error)]
pub enum RunError<E> {
    /// The simulation went wrong; the run holds the failed state and its last good frame index.
    #[error(transparent)]
    Dynamics(DynamicsError),
    /// The observer failed.
    #[error("{0}")]
    Observer(E),
}

/// Told of a run's events, in order: the frame at the start (new runs only), then per step the
/// frame due (if any) and the step.
pub trait Observer<const D: usize> {
    /// The observer's failure.
    type Error;

    /// Scheduled frame `frame` is due at the run's current state.
    fn frame(&mut self, run: &Run<D>, frame: usize) -> Result<(), Self::Error>;

    /// A step was taken and recorded.
    fn step(&mut self, _run: &Run<D>) -> Result<Control, Self::Error> {
        Ok(Control::Continue)
    }
}

/// An observer that keeps nothing (the run's history and probes still record everything).
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;

impl<const D: usize> Observer<D> for Quiet {
    type Error = std::convert::Infallible;
    fn frame(&mut self, _run: &Run<D>, _frame: usize) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// A simulation in progress with what it records.
#[derive(Debug)]
pub struct Run<const D: usize> {
    /// The simulation.
    pub simulation: Simulation<D>,
    /// The probes, recorded every step.
    pub probes: Vec<Probe>,
    /// The named node sets whose reactions are recorded.
    pub reaction_sets: Vec<(String, Vec<usize>)>,
    /// The energy monitor and tables.
    pub history: History,
    /// The frame schedule.
    pub schedule: Schedule,
    /// The finest spacing `h` of the cloud (the CFL length).
    pub spacing: f64,
    /// The last scheduled frame told to an observer.
    frame: usize,
    /// Whether frame 0 has been told.
    started: bool,
}

impl<const D: usize> Run<D> {
    /// A new run at `t = 0`; its history's stride keeps the tables within
    /// [`TABLE_ROWS`] rows, and holds the first row.
    pub fn new(
        simulation: Simulation<D>,
        probes: Vec<Probe>,
        reaction_sets: Vec<(String, Vec<usize>)>,
        schedule: Schedule,
        spacing: f64,
    ) -> Self {
        let stride = History::stride_for(schedule.end_time, simulation.time_step());
        let mut run = Self {
            simulation,
            probes,
            reaction_sets,
            history: History::with_stride(stride),
            schedule,
            spacing,
            frame: 0,
            started: false,
        };
        run.record(true);
        run
    }

    /// A run continued from its saved history and probes under `schedule`, which may end later
    /// than the saved run's: the frames it makes due up to the saved time count as told, so the
    /// next frame is the first one after the restart (with the saved schedule, the one an
    /// uninterrupted run would write next).
    pub fn resumed(
        simulation: Simulation<D>,
        probes: Vec<Probe>,
        reaction_sets: Vec<(String, Vec<usize>)>,
        schedule: Schedule,
        spacing: f64,
        history: History,
    ) -> Self {
        let frame = schedule.due(simulation.state.time);
        Self {
            simulation,
            probes,
            reaction_sets,
            history,
            schedule,
            spacing,
            frame,
            started: true,
        }
    }

    /// The last scheduled frame told to an observer (the last good one after a failure).
    pub fn frame(&self) -> usize {
        self.frame
    }

    /// The total reaction of each reaction set ([`Simulation::reactions`]).
    pub fn reaction_totals(&self) -> Vec<Point<D>> {
        let reactions = self.simulation.reactions();
        self.reaction_sets
            .iter()
            .map(|(_, nodes)| nodes.iter().map(|&i| reactions[i]).sum())
            .collect()
    }

    /// Steps until `t ≥ end` (to within `10⁻¹²` relative), recording every step, telling the
    /// observer of the frames the schedule makes due and of every step.
    ///
    /// # Errors
    /// [`RunError::Dynamics`] when a step fails (the run then holds the failed state, and
    /// [`frame`](Self::frame) the last good frame); [`RunError::Observer`] when the observer
    /// does.
    pub fn run_until<O: Observer<D>>(
        &mut self,
        end: f64,
        observer: &mut O,
    ) -> Result<Ending, RunError<O::Error>> {
        if !self.started {
            observer.frame(self, 0).map_err(RunError::Observer)?;
            self.started = true;
        }
        while self.simulation.state.time < end * (1.0 - 1e-12) {
            self.simulation.step().map_err(RunError::Dynamics)?;
            let row = self.simulation.state.step % self.history.stride == 0;
            self.record(row);
            let due = self.schedule.due(self.simulation.state.time);
            if due > self.frame {
                self.frame = due;
                observer.frame(self, due).map_err(RunError::Observer)?;
            }
            if observer.step(self).map_err(RunError::Observer)? == Control::Stop {
                return Ok(Ending::Stopped);
            }
        }
        Ok(Ending::Reached)
    }

    fn record(&mut self, row: bool) {
        let reactions = (row && !self.reaction_sets.is_empty()).then(|| self.reaction_totals());
        self.history
            .record(&self.simulation, &mut self.probes, reactions, row);
    }
}
