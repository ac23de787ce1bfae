//! What the CLI keeps of a dynamics run's reference operators once the run has taken them over
//! ([`Problem::start`](nodal_dynamics::Problem::start) owns the stencils and the gradient): the
//! per-node arrays of the frames and the figures of the summary.

use nodal_core::discretise::{CorrectionReport, Discretisation};
use nodal_core::neighbours::Bodies;
use nodal_core::Point;

/// The reference operators' figures and per-node arrays that outlive them.
pub struct ReferenceFacts<const D: usize> {
    /// Wall-clock seconds per stage of the discretisation.
    pub timings: Vec<(&'static str, f64)>,
    /// `‖∇*1‖_L2` of the reference gradient.
    pub compat_error_l2: f64,
    /// The cost of its compatibility correction, if one ran.
    pub correction: Option<CorrectionReport>,
    /// The bodies of the stencil graph.
    pub bodies: Bodies,
    /// `|N(i)|` per node.
    pub neighbour_counts: Vec<u32>,
    /// `∇*1_j` per node.
    pub dual_one: Vec<Point<D>>,
    /// The number of directed pairs.
    pub pair_count: usize,
}

impl<const D: usize> ReferenceFacts<D> {
    /// The facts of `disc`.
    pub fn of(disc: &Discretisation<D>) -> Self {
        Self {
            timings: disc.timings.clone(),
            compat_error_l2: disc.compatibility.l2,
            correction: disc.correction.clone(),
            bodies: disc.bodies.clone(),
            neighbour_counts: crate::problems::neighbour_counts(&disc.neighbours),
            dual_one: disc.dual_one(),
            pair_count: disc.neighbours.pair_count(),
        }
    }
}
