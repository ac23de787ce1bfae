//! Tests of the operators on generated clouds: consistency, integration by parts, compatibility.
//! The fixtures ([`Setup`] and the layouts) also serve the tests of the corrections.

mod consistency;
mod dual;
mod errors;
mod quadratic;
mod scaling;
mod volume;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::cloud::{generate, BoundaryMode, CloudSpec, Layout, NodeKind, PointCloud};
use crate::geometry::Cuboid;
use crate::kernel::{Kernel, KernelKind, MAX_MOMENT_CONDITION};
use crate::neighbours::{cloud_stencils, find_neighbours, Neighbours, SearchMethod};
use crate::Point;

/// Support ratio `H/h` of every test (Wendland C2, `docs/theory.md`).
pub(crate) const SUPPORT_RATIO: f64 = 2.6;

/// How the nodal volumes are chosen.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Volumes {
    /// `V_i = h^D`.
    Lattice,
    /// Shepard volumes `V_i = 1 / (W(0) + Σ_j W_ij)`.
    Shepard,
}

/// A cloud with its stencils, kernels and volumes.
pub(crate) struct Setup<const D: usize> {
    pub(crate) cloud: PointCloud<D>,
    pub(crate) neighbours: Neighbours,
    pub(crate) kernels: PairKernels<D>,
    pub(crate) volumes: Vec<f64>,
}

impl<const D: usize> Setup<D> {
    /// The unit box `[0, 1]^D` filled at spacing `h`.
    pub(crate) fn unit_box(
        h: f64,
        layout: Layout,
        boundary: BoundaryMode,
        volumes: Volumes,
    ) -> Self {
        let domain = Cuboid::new(Point::<D>::zeros(), Point::<D>::repeat(1.0)).unwrap();
        let spec = CloudSpec {
            spacing: h,
            layout,
            boundary,
            grading: None,
        };
        Self::from_cloud(generate(&domain, &spec).unwrap(), volumes)
    }

    pub(crate) fn from_cloud(cloud: PointCloud<D>, volumes: Volumes) -> Self {
        let h = cloud.spacing;
        let kernel = Kernel::<D>::new(KernelKind::WendlandC2, SUPPORT_RATIO * h).unwrap();
        let neighbours = cloud_stencils(&cloud, kernel.support(), SearchMethod::CellList).unwrap();
        let kernels = PairKernels::new(&cloud.points, &neighbours, &kernel);
        let volumes = match volumes {
            Volumes::Lattice => vec![h.powi(D as i32); cloud.len()],
            Volumes::Shepard => (0..cloud.len())
                .map(|i| {
                    let range = neighbours.offsets()[i]..neighbours.offsets()[i + 1];
                    1.0 / (kernels.self_value[i] + kernels.value[range].iter().sum::<f64>())
                })
                .collect(),
        };
        Self {
            cloud,
            neighbours,
            kernels,
            volumes,
        }
    }

    pub(crate) fn gradient(&self, kind: GradientKind) -> Gradient<D> {
        let (points, volumes) = (&self.cloud.points, &self.volumes);
        build_gradient(kind, points, &self.neighbours, &self.kernels, volumes).unwrap()
    }

    /// `Γ_j ≈ h^{D−1} n_j` at the boundary nodes of the fitted unit box (a node on `m` faces
    /// owns `2^{1−m}` of an `h^{D−1}` patch of each), zero elsewhere.
    pub(crate) fn box_boundary_weights(&self) -> Vec<Point<D>> {
        let h = self.cloud.spacing;
        let tolerance = 1e-9 * h;
        self.cloud
            .points
            .iter()
            .zip(&self.cloud.kinds)
            .map(|(x, kind)| {
                if *kind != NodeKind::Boundary {
                    return Point::<D>::zeros();
                }
                let n = Point::<D>::from_fn(|k, _| {
                    if x[k].abs() < tolerance {
                        -1.0
                    } else if (x[k] - 1.0).abs() < tolerance {
                        1.0
                    } else {
                        0.0
                    }
                });
                let faces = n.iter().filter(|c| **c != 0.0).count() as i32;
                n * (h.powi(D as i32 - 1) * 0.5_f64.powi(faces - 1))
            })
            .collect()
    }
}

/// `±25 %` jittered lattice with `seed`.
pub(crate) fn jittered(seed: u64) -> Layout {
    Layout::Jittered { jitter: 0.25, seed }
}

/// Uniform random numbers in `[−1, 1]`, one per node.
pub(crate) fn random_scalars(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| rng.random_range(-1.0..=1.0)).collect()
}

/// Uniform random vectors in `[−1, 1]^D`, one per node.
pub(crate) fn random_vectors<const D: usize>(n: usize, seed: u64) -> Vec<Point<D>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| Point::<D>::from_fn(|_, _| rng.random_range(-1.0..=1.0)))
        .collect()
}
