//! Tests of the embedded boundary: sites, boundary measures, the precondition. The fixtures
//! ([`Setup`], the domains) also serve the tests of the embedded corrections.

mod boundary;

use nalgebra::SMatrix;

use super::*;
use crate::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use crate::geometry::{Ball, Cuboid, Difference, Sdf, Shape};
use crate::kernel::PairKernels;
use crate::kernel::{Kernel, KernelKind};
use crate::neighbours::{cloud_stencils, Bodies, Neighbours, SearchMethod};
use crate::operator::{build_gradient, Gradient, GradientKind};
use crate::volume::{voronoi_cells_2d, voronoi_cells_3d, VoronoiCells};
use crate::Point;

/// `±20 %` jittered lattice (`docs/theory.md` §4 prototype).
pub(crate) fn jittered(seed: u64) -> Layout {
    Layout::Jittered { jitter: 0.2, seed }
}

/// The disk of radius 0.38 centred at `(0.5, 0.5)`.
pub(crate) fn disk() -> Ball<2> {
    Ball::new(Point::from([0.5, 0.5]), 0.38).unwrap()
}

/// `[0, 2] × [0, 1]` minus the disk of radius 0.25 at `(1, 0.5)`: area `2 − π/16`,
/// perimeter `6 + π/2`.
pub(crate) fn plate() -> Difference<2> {
    Difference::new(
        Box::new(Cuboid::new(Point::from([0.0, 0.0]), Point::from([2.0, 1.0])).unwrap())
            as Shape<2>,
        Box::new(Ball::new(Point::from([1.0, 0.5]), 0.25).unwrap()),
    )
    .unwrap()
}

/// The ball of radius 0.5 centred at `(0.5, 0.5, 0.5)`.
pub(crate) fn ball() -> Ball<3> {
    Ball::new(Point::<3>::repeat(0.5), 0.5).unwrap()
}

/// Support ratio: `H = 3h`, what the 2D Voronoi cells of jittered embedded clouds need.
pub(crate) const SUPPORT_RATIO: f64 = 3.0;
/// Pair radius `1.5 h`.
pub(crate) const PAIR_RATIO: f64 = 1.5;

/// An embedded cloud with stencils, kernels, Voronoi cells and fixed boundary points.
pub(crate) struct Setup<const D: usize> {
    pub(crate) cloud: PointCloud<D>,
    pub(crate) neighbours: Neighbours,
    /// The connected parts of the stencil graph.
    pub(crate) bodies: Bodies,
    pub(crate) kernels: PairKernels<D>,
    pub(crate) cells: VoronoiCells<D>,
    /// Boundary points before the fix of the precondition.
    pub(crate) raw: BoundaryPoints<D>,
    /// After the fix.
    pub(crate) boundary: BoundaryPoints<D>,
    pub(crate) matrix_volumes: Vec<SMatrix<f64, D, D>>,
}

impl<const D: usize> Setup<D> {
    pub(crate) fn new(
        domain: &dyn Sdf<D>,
        h: f64,
        layout: Layout,
        cells: impl Fn(&[Point<D>], &Neighbours) -> VoronoiCells<D>,
    ) -> Self {
        let spec = CloudSpec {
            spacing: h,
            layout,
            boundary: BoundaryMode::Embedded,
            grading: None,
        };
        let cloud = generate(domain, &spec).unwrap();
        let kernel = Kernel::<D>::new(KernelKind::WendlandC2, SUPPORT_RATIO * h).unwrap();
        let neighbours = cloud_stencils(&cloud, kernel.support(), SearchMethod::CellList).unwrap();
        let kernels = PairKernels::new(&cloud.points, &neighbours, &kernel);
        let cells = cells(&cloud.points, &neighbours);
        let outside = lattice_outside_sites(domain, &spec, PAIR_RATIO * h).unwrap();
        let raw = BoundaryPoints::pair(
            domain,
            &cloud.points,
            &cells.boundary_measure,
            &outside,
            PAIR_RATIO * h,
        )
        .unwrap();
        let bodies = Bodies::new(&neighbours);
        let boundary = raw.fixed(&bodies, &cells.volumes).unwrap();
        let matrix_volumes = matrix_volumes(&cloud.points, &cells.volumes, &boundary).unwrap();
        Self {
            cloud,
            neighbours,
            bodies,
            kernels,
            cells,
            raw,
            boundary,
            matrix_volumes,
        }
    }

    pub(crate) fn gradient(&self, kind: GradientKind) -> Gradient<D> {
        let (points, volumes) = (&self.cloud.points, &self.cells.volumes);
        build_gradient(kind, points, &self.neighbours, &self.kernels, volumes).unwrap()
    }
}

pub(crate) fn setup_2d(domain: &dyn Sdf<2>, h: f64, seed: u64) -> Setup<2> {
    Setup::new(domain, h, jittered(seed), |p, nb| {
        voronoi_cells_2d(p, nb, domain).unwrap()
    })
}

pub(crate) fn setup_3d(domain: &dyn Sdf<3>, h: f64, seed: u64, samples: usize) -> Setup<3> {
    Setup::new(domain, h, jittered(seed), |p, nb| {
        voronoi_cells_3d(p, nb, domain, samples).unwrap()
    })
}
