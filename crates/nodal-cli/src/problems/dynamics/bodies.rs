//! The bodies of a dynamics run — the `[[bodies]]` of the case by name, or else the connected
//! parts of the cloud by index —, their metrics, and the warning that two named bodies are
//! bonded.

use nodal_core::neighbours::{Bodies, Neighbours};
use nodal_dynamics::problem::parts;
use nodal_dynamics::{Problem, Run};

use crate::io::summary::Metrics;
use crate::progress::Progress;

/// The body of every particle and the bodies' names.
pub struct BodyLabels {
    /// The body of particle `i`.
    pub of: Vec<u32>,
    /// The name of body `b` (its index when the case names none).
    pub names: Vec<String>,
    /// How many of `names` the case gave (`[[bodies]]`; 0 without).
    named: usize,
}

impl BodyLabels {
    /// The parts of `problem` (a last body "other" holds the particles of none, if any), or
    /// without parts the connected `components` of the cloud.
    pub fn new<const D: usize>(problem: &Problem<D>, components: &Bodies) -> Self {
        if problem.parts.is_empty() {
            return Self {
                of: components.of.clone(),
                names: (0..components.count).map(|b| b.to_string()).collect(),
                named: 0,
            };
        }
        let of = parts::labels(&problem.parts, components.of.len());
        let mut names: Vec<String> = problem
            .parts
            .iter()
            .map(|p| p.nodes.name.clone().unwrap_or_default())
            .collect();
        let named = names.len();
        if of.iter().any(|&b| b as usize == named) {
            names.push("other".into());
        }
        Self { of, names, named }
    }

    /// Warns once for every two named bodies that a stencil of `neighbours` joins: their
    /// particles are within the kernel support `support` of each other, so the operators make
    /// them one piece of two materials (bonded, no contact between them).
    pub fn warn_bonded(&self, neighbours: &Neighbours, support: f64, progress: &Progress) {
        if self.named == 0 {
            return;
        }
        let mut reported = Vec::new();
        for (i, &a) in self.of.iter().enumerate() {
            for &j in neighbours.neighbours(i) {
                let b = self.of[j as usize];
                if a < b && !reported.contains(&(a, b)) {
                    reported.push((a, b));
                    progress.warn(&format!(
                        "{} and {} are bonded: their particles are closer than the kernel \
                         support {support:.3e}, so they move as one piece of two materials; \
                         leave a gap wider than the support between them for them to meet by \
                         dynamics.contact instead",
                        self.describe(a),
                        self.describe(b)
                    ));
                }
            }
        }
    }

    /// `body "ring"`, or for the particles of no body, what they are.
    fn describe(&self, b: u32) -> String {
        if (b as usize) < self.named {
            format!("body {:?}", self.names[b as usize])
        } else {
            "the particles of no body".into()
        }
    }

    /// `bodies`, and with several or with `walls`: per body `body_<name>_mass`,
    /// `_velocity_<axis>`, `_centre_<axis>` (mass-weighted), `_kinetic` and `_stored`; and
    /// `body_gap_ratio`, the smallest distance between particles of different connected parts
    /// over `h` (capped at 10).
    pub fn metrics<const D: usize>(
        &self,
        metrics: &mut Metrics,
        run: &Run<D>,
        components: &Bodies,
        walls: bool,
    ) {
        let count = self.names.len();
        metrics.insert("bodies".into(), count as f64);
        if count < 2 && !walls {
            return;
        }
        for (name, motion) in self.names.iter().zip(run.body_motion(&self.of, count)) {
            metrics.insert(format!("body_{name}_mass"), motion.mass);
            for (c, axis) in ["x", "y", "z"].iter().take(D).enumerate() {
                metrics.insert(format!("body_{name}_velocity_{axis}"), motion.velocity[c]);
                metrics.insert(format!("body_{name}_centre_{axis}"), motion.centre[c]);
            }
            metrics.insert(format!("body_{name}_kinetic"), motion.kinetic);
            metrics.insert(format!("body_{name}_stored"), motion.stored);
        }
        if components.count > 1 {
            metrics.insert(
                "body_gap_ratio".into(),
                run.body_gap_ratio(&components.of, 10.0),
            );
        }
    }
}
