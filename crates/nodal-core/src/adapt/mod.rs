//! [`adapt`]: cloud adaptation by the uniform-pressure flow (`docs/theory.md` §6; Fougeron, Pierrot,
//! Aubry, ECCOMAS 2016).
//!
//! A uniform pressure `P_u` exerts on node `i` the force `−V_i ∇*_i P_u`, which vanishes for
//! every node exactly when the operator pair is compatible (`∇*1 = 0`). Moving the nodes along
//! it drives the cloud toward a compatible arrangement: with Shepard volumes and their
//! volume-derived dual, `−V_i ∇*_i 1 = ∂V_tot/∂x_i` and the flow climbs `V_tot = Σ V_i` — the
//! background-pressure term of Adami, Hu & Adams (JCP 2013). Here the flow uses whatever
//! gradient, volumes and boundary model the discretisation is configured with, without its
//! correction (the adaptation is what is meant to make it unnecessary):
//!
//! `x_i ← x_i + δx_i`, `δx_i = −α_k h_i² (∇*1)_i = α_k h_i² C_i / V_i`,
//!
//! each move capped at `max_move · h_i`, then constrained by the domain ([`constrained_positions`]):
//! interior nodes stay at `φ ≤ max(−margin · h_i, φ(x_i))`, boundary nodes of a fitted cloud
//! slide tangentially and are projected back onto ∂Ω, boundary nodes at sharp points (corners,
//! edges) do not move ([`motions`]). The operators are rebuilt from scratch on every trial cloud
//! ([`discretise`]: neighbours, kernels, cells, volumes, boundary model, gradient).
//!
//! **Backtracking.** A trial step is accepted only if it does not increase `‖∇*1‖_L2`;
//! otherwise `α_k` is halved and the step retried from the same cloud. After an accepted step
//! `α_k` grows back by 1.5×, up to `α`. The flow stops after `iterations` accepted steps, when
//! `‖∇*1‖_L2 ≤ target`, or when `α_k` has fallen below `α / 2¹⁰` (no step that lowers the defect
//! was found: the flow has stalled).

mod error;
mod moves;
#[cfg(test)]
mod tests;

pub use error::AdaptError;
pub use moves::{constrained_positions, motions, proposed_moves, Motion};

use crate::cloud::{CloudSpec, PointCloud};
use crate::discretise::{
    discretise, CorrectionChoice, Discretisation, DiscretisationSpec, DiscretiseError,
};
use crate::geometry::Sdf;
use crate::kernel::Kernel;
use crate::operator::Compatibility;
use crate::volume::{Dim, VoronoiCellsIn};

/// Growth of the step after an accepted iteration.
const STEP_GROWTH: f64 = 1.5;

/// Halvings of the step below `α` after which the flow is declared stalled.
const MAX_HALVINGS: i32 = 10;

/// The parameters of the flow; the field names are the keys of `[adapt]` in a case file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptSpec {
    /// `α`: the step of `δx_i = −α h_i² (∇*1)_i`, dimensionless (`> 0`).
    pub step: f64,
    /// The largest number of accepted iterations (`≥ 1`).
    pub iterations: usize,
    /// Stop as soon as `‖∇*1‖_L2 ≤ target` (`> 0`); `None`: run all iterations.
    pub target: Option<f64>,
    /// The largest move of a node in one iteration, over `h_i` (in `(0, 0.5]`).
    pub max_move: f64,
    /// Interior nodes end at `φ ≤ −margin · h_i` (or no nearer to ∂Ω than they started), in
    /// `[0, 0.5)`.
    pub margin: f64,
}

impl Default for AdaptSpec {
    /// `α = 0.05` (`docs/theory.md` §6's prototype), 100 iterations, no target, moves of at most
    /// `0.1 h` per iteration, margin `0.25 h`.
    fn default() -> Self {
        Self {
            step: 0.05,
            iterations: 100,
            target: None,
            max_move: 0.1,
            margin: 0.25,
        }
    }
}

impl AdaptSpec {
    /// Checks every parameter against its range.
    ///
    /// # Errors
    /// [`AdaptError::InvalidParameter`] naming the first parameter out of range.
    pub fn validate(&self) -> Result<(), AdaptError> {
        let bad = |parameter, value, allowed| {
            Err(AdaptError::InvalidParameter {
                parameter,
                value,
                allowed,
            })
        };
        if !(self.step.is_finite() && self.step > 0.0) {
            return bad("step", self.step, "a positive number");
        }
        if self.iterations == 0 {
            return bad("iterations", 0.0, "at least 1");
        }
        if let Some(t) = self.target {
            if !(t.is_finite() && t > 0.0) {
                return bad("target", t, "a positive number");
            }
        }
        if !(self.max_move > 0.0 && self.max_move <= 0.5) {
            return bad("max_move", self.max_move, "(0, 0.5] (a fraction of h)");
        }
        if !(self.margin >= 0.0 && self.margin < 0.5) {
            return bad("margin", self.margin, "[0, 0.5) (a fraction of h)");
        }
        Ok(())
    }
}

/// One accepted iteration (iteration 0: the initial cloud).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptRecord {
    /// The iteration.
    pub iteration: usize,
    /// `‖∇*1‖_L2` and `max_j |∇*1_j|` of the classical operators on the cloud after it.
    pub compatibility: Compatibility,
    /// `max_i |δx_i| / h_i` of the iteration (0 for iteration 0).
    pub largest_move: f64,
    /// The step `α_k` it used (0 for iteration 0).
    pub step: f64,
}

/// Why the flow stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// `‖∇*1‖_L2 ≤ target`.
    Target,
    /// [`AdaptSpec::iterations`] accepted iterations.
    IterationLimit,
    /// No step down to `α / 2¹⁰` lowered `‖∇*1‖_L2`.
    Stalled,
}

/// The adapted cloud and how it got there.
#[derive(Clone, Debug)]
pub struct Adapted<const D: usize> {
    /// The cloud after the last accepted iteration (same nodes, kinds and spacings).
    pub cloud: PointCloud<D>,
    /// One record per accepted iteration, the initial cloud first.
    pub history: Vec<AdaptRecord>,
    /// Trial clouds whose operators were built (accepted and rejected steps).
    pub trials: usize,
    /// Why the flow stopped.
    pub stop: StopReason,
    /// The classical (uncorrected) operators of [`cloud`](Self::cloud).
    pub discretisation: Discretisation<D>,
}

impl<const D: usize> Adapted<D> {
    /// The accepted iterations.
    pub fn iterations(&self) -> usize {
        self.history.len() - 1
    }
}

/// Moves the nodes of `cloud` by the uniform-pressure flow of the operators `spec` builds
/// (without their correction), as described in the [module documentation](self); `lattice`,
/// `kernel` and `domain` are those [`discretise`] takes. `report` sees every record as it is
/// made (iteration 0 first).
///
/// The nodes keep their order, kinds and spacings; interior nodes stay inside Ω (beyond the
/// margin), boundary nodes on ∂Ω, sharp boundary points in place. The result is the same on
/// any thread count.
///
/// # Errors
/// [`AdaptError::InvalidParameter`] for a parameter out of range; [`AdaptError::Discretise`]
/// when the operators of a cloud cannot be built.
pub fn adapt<const D: usize>(
    cloud: &PointCloud<D>,
    lattice: Option<&CloudSpec>,
    kernel: &Kernel<D>,
    domain: &dyn Sdf<D>,
    spec: &DiscretisationSpec,
    parameters: &AdaptSpec,
    mut report: impl FnMut(&AdaptRecord),
) -> Result<Adapted<D>, AdaptError>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    parameters.validate()?;
    let classical = DiscretisationSpec {
        correction: CorrectionChoice::None,
        ..spec.clone()
    };
    let build = |c: &PointCloud<D>, iteration| {
        discretise(c, lattice, kernel, domain, &classical)
            .map_err(|source: DiscretiseError| AdaptError::Discretise { iteration, source })
    };
    let motion = motions(cloud, domain);
    let mut current = cloud.clone();
    let mut operators = build(&current, 0)?;
    let first = AdaptRecord {
        iteration: 0,
        compatibility: operators.compatibility,
        largest_move: 0.0,
        step: 0.0,
    };
    report(&first);
    let mut history = vec![first];
    let reached = |c: &Compatibility| parameters.target.is_some_and(|t| c.l2 <= t);
    let smallest_step = parameters.step * 0.5_f64.powi(MAX_HALVINGS);
    let mut step = parameters.step;
    let mut trials = 0;
    let mut stop = StopReason::IterationLimit;
    while history.len() <= parameters.iterations {
        if reached(&operators.compatibility) {
            stop = StopReason::Target;
            break;
        }
        if step < smallest_step {
            stop = StopReason::Stalled;
            break;
        }
        let delta = proposed_moves(
            &current,
            &operators.compatibility_vectors,
            &operators.volumes,
            step,
            parameters.max_move,
        );
        let points = constrained_positions(&current, &motion, &delta, domain, parameters.margin);
        let trial = PointCloud {
            points,
            kinds: current.kinds.clone(),
            spacing: current.spacing,
            node_spacing: current.node_spacing.clone(),
        };
        trials += 1;
        let trial_operators = build(&trial, history.len())?;
        if trial_operators.compatibility.l2 > operators.compatibility.l2 {
            step *= 0.5;
            continue;
        }
        let largest_move = (0..trial.len())
            .map(|i| (trial.points[i] - current.points[i]).norm() / current.spacing_of(i))
            .fold(0.0, f64::max);
        let record = AdaptRecord {
            iteration: history.len(),
            compatibility: trial_operators.compatibility,
            largest_move,
            step,
        };
        report(&record);
        history.push(record);
        current = trial;
        operators = trial_operators;
        step = (step * STEP_GROWTH).min(parameters.step);
    }
    if stop == StopReason::IterationLimit && reached(&operators.compatibility) {
        stop = StopReason::Target;
    }
    Ok(Adapted {
        cloud: current,
        history,
        trials,
        stop,
        discretisation: operators,
    })
}
