//! What a dynamics run does on the clock between its frames: a checkpoint every
//! `dynamics.checkpoint_every` (steps or wall-clock time), and one line, once the first steps
//! have been timed, with the wall time the whole run will take at their rate.

use std::time::{Duration, Instant};

use nodal_dynamics::Run;

use crate::case::settings_dynamics::CheckpointEvery;

/// Wall time over which the first steps are timed for the estimate.
const ESTIMATE_AFTER: Duration = Duration::from_secs(2);

/// The clock of a run's stepping.
pub struct Cadence {
    every: Option<CheckpointEvery>,
    last_checkpoint: (u64, Instant),
    start: (u64, Instant),
    estimated: bool,
}

impl Cadence {
    /// The clock of a run checkpointing `every`; it starts with [`Cadence::begin`].
    pub fn new(every: Option<CheckpointEvery>) -> Self {
        let now = Instant::now();
        Self {
            every,
            last_checkpoint: (0, now),
            start: (0, now),
            estimated: false,
        }
    }

    /// The stepping starts (or goes on) now, at step `step`, just after a checkpoint.
    pub fn begin(&mut self, step: u64) {
        let now = Instant::now();
        self.last_checkpoint = (step, now);
        self.start = (step, now);
    }

    /// Whether a checkpoint is due at `step`; if so, the interval starts again.
    pub fn checkpoint_due(&mut self, step: u64) -> bool {
        let (last_step, last_time) = self.last_checkpoint;
        let due = match self.every {
            None => false,
            Some(CheckpointEvery::Steps(n)) => step >= last_step + n,
            Some(CheckpointEvery::Seconds(s)) => last_time.elapsed().as_secs_f64() >= s,
        };
        if due {
            self.checkpoint_written(step);
        }
        due
    }

    /// A checkpoint was written at `step` (with a frame): the interval starts again.
    pub fn checkpoint_written(&mut self, step: u64) {
        self.last_checkpoint = (step, Instant::now());
    }

    /// Once, after the first [`ESTIMATE_AFTER`] of stepping: the wall time of the `remaining`
    /// steps at the rate of the steps taken so far, `t_rest = remaining · t_elapsed / n_taken`.
    pub fn estimate(&mut self, step: u64, remaining: f64) -> Option<String> {
        let (first, start) = self.start;
        let elapsed = start.elapsed();
        if self.estimated || elapsed < ESTIMATE_AFTER || step == first {
            return None;
        }
        self.estimated = true;
        let per_step = elapsed.as_secs_f64() / (step - first) as f64;
        Some(format!(
            "{} steps took {:.1} s: about {} more to the end",
            step - first,
            elapsed.as_secs_f64(),
            duration(per_step * remaining)
        ))
    }
}

/// The wall time of a run before its start, for `nodal check`: up to [`TIMED_STEPS`] steps of
/// `run` are taken (for at most [`TIMED_WALL`]), and their mean wall time times `steps` is the
/// estimate. Returns the steps timed and the estimate in seconds; `None` if no step was taken
/// (a step failed, or none is left).
pub fn wall_estimate<const D: usize>(run: &mut Run<D>, steps: f64) -> Option<(u32, f64)> {
    let clock = Instant::now();
    let mut timed = 0;
    while timed < TIMED_STEPS && f64::from(timed) < steps && clock.elapsed() < TIMED_WALL {
        run.simulation.step().ok()?;
        timed += 1;
    }
    (timed > 0).then(|| {
        (
            timed,
            clock.elapsed().as_secs_f64() / f64::from(timed) * steps,
        )
    })
}

/// The most steps [`wall_estimate`] takes.
const TIMED_STEPS: u32 = 50;
/// The longest [`wall_estimate`] steps for.
const TIMED_WALL: Duration = Duration::from_secs(1);

/// `seconds` as `"42 s"`, `"7.5 min"`, `"3.2 h"` or `"4.1 days"`.
pub fn duration(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 172_800.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1} days", seconds / 86_400.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_interval_is_counted_from_the_last_checkpoint() {
        let mut cadence = Cadence::new(Some(CheckpointEvery::Steps(10)));
        cadence.begin(5);
        assert!(!cadence.checkpoint_due(14));
        assert!(cadence.checkpoint_due(15));
        assert!(!cadence.checkpoint_due(16));
        cadence.checkpoint_written(20);
        assert!(!cadence.checkpoint_due(29));
        assert!(cadence.checkpoint_due(30));
        assert!(!Cadence::new(None).checkpoint_due(1_000_000));
    }

    #[test]
    fn durations_read_in_the_unit_that_suits_them() {
        assert_eq!(duration(42.0), "42 s");
        assert_eq!(duration(450.0), "7.5 min");
        assert_eq!(duration(3.2 * 3600.0), "3.2 h");
        assert_eq!(duration(4.1 * 86_400.0), "4.1 days");
    }
}
