//! Tests of volume derivatives: finite differences for Shepard and partition-of-unity volumes
//! in 2D and 3D, the partition of unity, and the exact dual gradient of reproduced fields.

use super::*;
use crate::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use crate::geometry::{Cuboid, Sdf};
use crate::kernel::PairKernels;
use crate::kernel::{Kernel, KernelKind};
use crate::neighbours::{cloud_stencils, find_neighbours, Neighbours, SearchMethod};
use crate::operator::reverse_pairs;

/// Support over spacing of these tests.
const SUPPORT_RATIO: f64 = 2.6;

fn unit_box<const D: usize>() -> Cuboid<D> {
    Cuboid::new(Point::<D>::zeros(), Point::<D>::repeat(1.0)).unwrap()
}

fn jittered<const D: usize>(domain: &dyn Sdf<D>, h: f64, seed: u64) -> PointCloud<D> {
    let spec = CloudSpec {
        spacing: h,
        layout: Layout::Jittered { jitter: 0.25, seed },
        boundary: BoundaryMode::Fitted,
        grading: None,
    };
    generate(domain, &spec).unwrap()
}

/// The cloud's kernel and its stencils of radius `2H` (what [`partition_volumes`] needs).
fn setup<const D: usize>(cloud: &PointCloud<D>, h: f64) -> (Kernel<D>, Neighbours) {
    let kernel = Kernel::new(KernelKind::WendlandC4, SUPPORT_RATIO * h).unwrap();
    let reach = 2.0 * kernel.support() * (1.0 + 1e-9);
    let neighbours = find_neighbours(&cloud.points, reach, SearchMethod::CellList, true).unwrap();
    (kernel, neighbours)
}

/// Largest `|analytic − central difference|` over every `∂V_i/∂x_j`, relative to the largest
/// analytic entry. `volumes(points)` recomputes `V`; the stencils stay those of `points`.
fn fd_error<const D: usize>(
    points: &[Point<D>],
    neighbours: &Neighbours,
    derivatives: &VolumeDerivatives<D>,
    nodes: &[usize],
    step: f64,
    volumes: impl Fn(&[Point<D>]) -> Vec<f64>,
) -> f64 {
    let offsets = neighbours.offsets();
    let scale = derivatives
        .pairs
        .iter()
        .chain(&derivatives.diagonal)
        .map(|d| d.amax())
        .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for &j in nodes {
        for a in 0..D {
            let mut moved = points.to_vec();
            moved[j][a] += step;
            let plus = volumes(&moved);
            moved[j][a] -= 2.0 * step;
            let minus = volumes(&moved);
            for i in 0..points.len() {
                let fd = (plus[i] - minus[i]) / (2.0 * step);
                let analytic = if i == j {
                    derivatives.diagonal[i][a]
                } else {
                    match neighbours
                        .neighbours(i)
                        .iter()
                        .position(|&k| k as usize == j)
                    {
                        Some(p) => derivatives.pairs[offsets[i] + p][a],
                        None => 0.0,
                    }
                };
                worst = worst.max((fd - analytic).abs());
            }
        }
    }
    worst / scale
}

#[test]
fn shepard_derivatives_match_finite_differences() {
    let h = 0.2;
    let domain = unit_box::<2>();
    let cloud = jittered(&domain, h, 3);
    let kernel = Kernel::new(KernelKind::WendlandC2, SUPPORT_RATIO * h).unwrap();
    let nb = cloud_stencils(&cloud, kernel.support(), SearchMethod::CellList).unwrap();
    let pk = PairKernels::new(&cloud.points, &nb, &kernel);
    let v = shepard_volumes(&nb, &pk);
    let dv = shepard_derivatives(&nb, &pk, &v);
    let volumes = |p: &[Point<2>]| shepard_volumes(&nb, &PairKernels::new(p, &nb, &kernel));
    let nodes: Vec<usize> = (0..cloud.points.len()).step_by(5).collect();
    let error = fd_error(&cloud.points, &nb, &dv, &nodes, 1e-6 * h, volumes);
    assert!(error < 1e-6, "relative FD error {error:.2e}");
    // Shepard volumes do not sum to a constant: the uniform-pressure force is not zero.
    let reverse = reverse_pairs(&nb);
    let force = dv.total_volume_gradient(&nb, &reverse);
    assert!(force.iter().map(|f| f.norm()).fold(0.0, f64::max) > 1e-2 * h);
    // ... but they are translation invariant.
    for i in 0..cloud.points.len() {
        assert!(dv.translation_rate(&nb, i).norm() < 1e-12 * h, "node {i}");
    }
}

#[test]
fn voronoi_derivatives_match_finite_differences() {
    let h = 0.1;
    let domain = unit_box::<2>();
    for seed in [4, 9] {
        let cloud = jittered(&domain, h, seed);
        let nb = find_neighbours(&cloud.points, 2.6 * h, SearchMethod::CellList, true).unwrap();
        let dv = voronoi_derivatives_2d(&cloud.points, &nb, &domain).unwrap();
        let volumes = |p: &[Point<2>]| voronoi_cells_2d(p, &nb, &domain).unwrap().volumes;
        let nodes: Vec<usize> = (0..cloud.points.len()).step_by(3).collect();
        let error = fd_error(&cloud.points, &nb, &dv, &nodes, 1e-7 * h, volumes);
        assert!(error < 1e-6, "seed {seed}: relative FD error {error:.2e}");
        // Translation rate: −Γ_i, the boundary term of the clipped cells.
        let cells = voronoi_cells_2d(&cloud.points, &nb, &domain).unwrap();
        for i in 0..cloud.points.len() {
            let gap = (dv.translation_rate(&nb, i) + cells.boundary[i]).norm();
            assert!(gap < 1e-12, "node {i}: {gap:.2e}");
        }
    }
}

fn partition_fd<const D: usize>(h: f64, grid: IntegrationGrid, seed: u64) -> f64 {
    let domain = unit_box::<D>();
    let cloud = jittered(&domain, h, seed);
    let (kernel, nb) = setup(&cloud, h);
    let pu = partition_volumes(&cloud.points, &nb, &kernel, &domain, h, grid, &[]).unwrap();
    let volumes = |p: &[Point<D>]| {
        partition_volumes(p, &nb, &kernel, &domain, h, grid, &[])
            .unwrap()
            .volumes
    };
    let nodes: Vec<usize> = (0..cloud.points.len()).step_by(7).collect();
    fd_error(
        &cloud.points,
        &nb,
        &pu.derivatives,
        &nodes,
        1e-6 * h,
        volumes,
    )
}

#[test]
fn partition_derivatives_match_finite_differences_in_2d() {
    let grid = IntegrationGrid {
        cells_per_spacing: 2,
        order: 2,
    };
    for seed in [1, 2] {
        let error = partition_fd::<2>(0.25, grid, seed);
        assert!(error < 1e-6, "seed {seed}: relative FD error {error:.2e}");
    }
}

#[test]
fn partition_derivatives_match_finite_differences_in_3d() {
    let grid = IntegrationGrid {
        cells_per_spacing: 1,
        order: 2,
    };
    let error = partition_fd::<3>(0.34, grid, 5);
    assert!(error < 1e-6, "relative FD error {error:.2e}");
}

/// `Σ_i V_i` is the grid's measure of Ω (partition of unity), the dual gradient
/// `−Σ_i f_i ∂V_i/∂x_j / V_j` of a linear `f` is `∇f` to round-off at every node, and
/// `Σ_i ∂V_i/∂x_j = 0` (the volumes sum to a constant).
#[test]
fn partition_volumes_reproduce_linear_fields_exactly() {
    let h = 0.125;
    let domain = unit_box::<2>();
    let cloud = jittered(&domain, h, 7);
    let (kernel, nb) = setup(&cloud, h);
    let grid = IntegrationGrid {
        cells_per_spacing: 1,
        order: 2,
    };
    let pu = partition_volumes(&cloud.points, &nb, &kernel, &domain, h, grid, &[]).unwrap();
    assert!((pu.grid_measure - 1.0).abs() < 1e-14);
    let total: f64 = pu.volumes.iter().sum();
    assert!((total - pu.grid_measure).abs() < 1e-13, "{total}");
    let reverse = reverse_pairs(&nb);
    let slope = Point::<2>::new(0.7, -1.3);
    let f: Vec<f64> = cloud.points.iter().map(|x| 2.0 + slope.dot(x)).collect();
    let gradient = crate::operator::volume_gradient(&nb, &reverse, &pu.volumes, &pu.derivatives);
    for (j, g) in gradient.apply(&nb, &f).iter().enumerate() {
        assert!((g - slope).norm() < 1e-10, "node {j}: {g:?}");
    }
    let force = pu.derivatives.total_volume_gradient(&nb, &reverse);
    assert!(force.iter().all(|f| f.norm() < 1e-13), "∂V_tot/∂x ≠ 0");
}
