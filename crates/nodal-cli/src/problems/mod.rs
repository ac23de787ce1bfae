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
use nodal_core::correction::CorrectionError;
use nodal_core::discretise::{discretise, Discretisation, DiscretisationSpec, DiscretiseError};
use nodal_core::geometry::Sdf;
use nodal_core::kernel::Kernel;
use nodal_core::neighbours::Neighbours;
use nodal_core::volume::{Dim, VolumeError, VoronoiCellsIn};

use crate::error::InputError;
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

impl<const D: usize> RunCloud<'_, D> {
    /// The operators of this cloud by `spec`; a failure its input causes is bad input (exit
    /// 2, see [`input_fault`]).
    ///
    /// # Errors
    /// Those of [`discretise`].
    pub fn discretise(&self, spec: &DiscretisationSpec) -> anyhow::Result<Discretisation<D>>
    where
        Dim<D>: VoronoiCellsIn<D>,
    {
        discretise(self.cloud, self.spec, self.kernel, self.domain, spec)
            .map_err(|e| discretise_error(e, self.cloud, self.spec.is_some()))
    }
}

/// `e` as bad input when the case caused it ([`input_fault`]), else as it is.
pub fn discretise_error<const D: usize>(
    e: DiscretiseError,
    cloud: &PointCloud<D>,
    generated: bool,
) -> anyhow::Error {
    match input_fault(&e, cloud, generated) {
        Some(input) => input.into(),
        None => e.into(),
    }
}

/// The input key behind a discretisation failure, if the case caused it: Voronoi cells that no
/// stencil certifies (a cloud too coarse for its domain or very irregular: `cloud.spacing` for
/// a generated cloud, `cloud.file` for one read from a file), and a signed distance that jumps
/// (a shape whose coordinates lose precision: `domain`), and an exact correction whose factor
/// would not fit in memory (`operators.correction`).
pub fn input_fault<const D: usize>(
    e: &DiscretiseError,
    cloud: &PointCloud<D>,
    generated: bool,
) -> Option<InputError> {
    let h = cloud.spacing;
    match e {
        DiscretiseError::UncertifiedCells { radius } if generated => Some(InputError::key(
            "cloud.spacing",
            format!(
                "no stencil up to radius {radius:.4} ({:.1} h) certifies the Voronoi cells of \
                 the cloud of spacing {h}: it is too coarse for its domain (a few nodes across) \
                 or very irregular; refine it",
                radius / h
            ),
        )),
        DiscretiseError::UncertifiedCells { radius } => Some(InputError::key(
            "cloud.file",
            format!(
                "no stencil up to radius {radius:.4} ({:.1} × cloud.spacing = {h}) certifies the \
                 Voronoi cells of its {} points: they are farther apart than cloud.spacing says, \
                 too few across the domain, or very irregular",
                radius / h,
                cloud.len()
            ),
        )),
        DiscretiseError::Volumes(v @ VolumeError::DistanceJump { .. }) => {
            Some(InputError::key("domain", v))
        }
        DiscretiseError::Correction(CorrectionError::FactorTooLarge(f)) => Some(InputError::key(
            "operators.correction",
            format!(
                "the exact correction's Cholesky factor needs {}, more than the {} allowed \
                 (--max-memory, or the memory available when the run started): use \
                 correction = \"approximate\" (no factor), a larger spacing, or raise --max-memory",
                crate::error::bytes(f.needed as f64),
                crate::error::bytes(f.limit as f64)
            ),
        )),
        _ => None,
    }
}

/// The arrays every frame carries: `node_id`, `volume`, `neighbour_count`, `boundary` (0/1).
pub fn node_fields<const D: usize>(
    cloud: &PointCloud<D>,
    neighbour_counts: Vec<u32>,
    volumes: Vec<f64>,
) -> Vec<Field> {
    vec![
        Field::count("node_id", (0..cloud.len() as u32).collect()),
        Field::scalar("volume", volumes),
        Field::count("neighbour_count", neighbour_counts),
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

/// `|N(i)|` per node, as the frames store it.
pub fn neighbour_counts(neighbours: &Neighbours) -> Vec<u32> {
    neighbours.counts().into_iter().map(|c| c as u32).collect()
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

impl Evaluation {
    /// What `nodal check` keeps of a run whose operators were built and whose problem passed
    /// its checks: nothing (it reads only that the run got this far).
    pub fn checked() -> Self {
        Self {
            metrics: Metrics::new(),
            fields: Vec::new(),
            timings: Vec::new(),
            pairs: 0,
        }
    }
}
