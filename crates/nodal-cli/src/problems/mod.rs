//! One module per `case.problem`; each turns one run's cloud into an [`Evaluation`].

pub mod adaptation;
pub mod cloud;
pub mod diffusion;
pub mod dynamics;
pub mod elasticity;
pub mod fracture;
pub mod operators;
pub mod statics;

use nodal_core::cloud::{CloudSpec, NodeKind, PointCloud};
use nodal_core::geometry::Sdf;
use nodal_core::kernel::Kernel;
use nodal_core::neighbours::Neighbours;

use crate::io::summary::Metrics;
use crate::io::vtk::Field;

/// One run's cloud and what its operators are built from: the lattice spec, the kernel, the
/// body's domain and the node flags of each region.
pub struct RunCloud<'a, const D: usize> {
    /// The cloud.
    pub cloud: &'a PointCloud<D>,
    /// Its lattice spec, if generated.
    pub spec: Option<&'a CloudSpec>,
    /// The kernel.
    pub kernel: &'a Kernel<D>,
    /// The body's domain.
    pub domain: &'a dyn Sdf<D>,
    /// The node flags of each region.
    pub region_nodes: &'a [(String, Vec<u8>)],
}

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
