//! One module per `case.problem`; each turns one run's cloud into an [`Evaluation`].

pub mod cloud;
pub mod operators;

use crate::io::summary::Metrics;
use crate::io::vtk::Field;

/// What a problem computed on one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Named figures for `summary.json`.
    pub metrics: Metrics,
    /// Point-data arrays of the frame.
    pub fields: Vec<Field>,
    /// Wall-clock seconds per stage, in order.
    pub timings: Vec<(String, f64)>,
}
