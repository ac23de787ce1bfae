//! One module per `case.problem`; each turns one run's cloud into an [`Evaluation`].

pub mod adaptation;
pub mod cloud;
pub mod diffusion;
pub mod dynamics;
pub mod elasticity;
pub mod fracture;
pub mod operators;
pub mod statics;

use nodal_core::cloud::{NodeKind, PointCloud};
use nodal_core::neighbours::Neighbours;

use crate::io::summary::Metrics;
use crate::io::vtk::Field;

/// The arrays every frame carries: `node_id`, `volume`, `neighbour_count`, `boundary` (0/1).
pub fn node_fields<const D: usize>(
    cloud: &PointCloud<D>,
    neighbours: &Neighbours,
    volumes: Vec<f64>,
) -> Vec<Field> {
    vec![
        Field::count("node_id", (0..cloud.len() as u32).collect()),
        Field::scalar("volume", volumes),
        Field::count(
            "neighbour_count",
            neighbours.counts().into_iter().map(|c| c as u32).collect(),
        ),
        Field::flag(
            "boundary",
            cloud
                .kinds
                .iter()
                .map(|k| u8::from(*k == NodeKind::Boundary))
                .collect(),
        ),
    ]
}

/// What a problem computed on one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Named figures for `summary.json`.
    pub metrics: Metrics,
    /// Point-data arrays of the frame.
    pub fields: Vec<Field>,
    /// Wall-clock seconds per stage, in order.
    pub timings: Vec<(String, f64)>,
    /// Neighbour pairs of the cloud (for the progress line).
    pub pairs: usize,
}
