//! Tests of the 3D sub-grid Voronoi cells: lattice cube values, ball totals against the exact ones.

use std::f64::consts::PI;

use super::tests2d::gap_of;
use super::*;
use crate::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use crate::geometry::{Ball, Cuboid, Sdf};
use crate::neighbours::{find_neighbours, SearchMethod};

pub(super) fn cells_3d(
    domain: &dyn Sdf<3>,
    h: f64,
    layout: Layout,
    samples: usize,
) -> (PointCloud<3>, VoronoiCells<3>) {
    let spec = CloudSpec {
        spacing: h,
        layout,
        boundary: BoundaryMode::Fitted,
        grading: None,
    };
    let cloud = generate(domain, &spec).unwrap();
    let nb = find_neighbours(&cloud.points, 2.6 * h, SearchMethod::CellList, true).unwrap();
    let cells = voronoi_cells_3d(&cloud.points, &nb, domain, samples).unwrap();
    (cloud, cells)
}

pub(super) fn cube() -> Cuboid<3> {
    Cuboid::new(Point::<3>::zeros(), Point::<3>::repeat(1.0)).unwrap()
}

#[test]
fn lattice_cube_volumes_are_exact_for_even_samples() {
    let h = 0.125;
    for samples in [2, 4] {
        let (cloud, cells) = cells_3d(&cube(), h, Layout::Lattice, samples);
        for (i, p) in cloud.points.iter().enumerate() {
            let on_faces = p
                .iter()
                .filter(|&&c| c.abs() < 1e-12 || (c - 1.0).abs() < 1e-12)
                .count();
            let v = h.powi(3) / f64::from(1u32 << on_faces);
            assert!(
                (cells.volumes[i] - v).abs() < 1e-14,
                "m = {samples}, node {i} {p:?}"
            );
        }
        let err = (cells.total_volume() - 1.0).abs();
        let area: f64 = cells.boundary_measure.iter().sum();
        let gamma: Point<3> = cells.boundary.iter().sum();
        let gap = gap_of(&cloud.points, &cells);
        eprintln!(
            "lattice cube m = {samples}: |ΣV − 1| = {err:.2e}, Σs − 6 = {:.3e}, |ΣΓ| = {:.2e}, {gap:?}",
            area - 6.0,
            gamma.norm()
        );
        assert!(err < 1e-12);
        assert!(gamma.norm() < 1e-12);
        // Smeared delta near the edges: the area is overestimated by O(δ) (see the report).
        assert!((area - 6.0).abs() < 0.2 / samples as f64);
    }
}

#[test]
fn ball_volume_error_decreases() {
    let ball = Ball::new(Point::<3>::repeat(0.5), 0.5).unwrap();
    let (exact_v, exact_s) = (PI / 6.0, PI);
    let mut previous = f64::INFINITY;
    for samples in [2, 4, 8] {
        let (cloud, cells) = cells_3d(&ball, 0.1, Layout::Lattice, samples);
        let err = (cells.total_volume() - exact_v).abs() / exact_v;
        let area: f64 = cells.boundary_measure.iter().sum();
        let serr = (area - exact_s).abs() / exact_s;
        let gamma: Point<3> = cells.boundary.iter().sum();
        let gap = gap_of(&cloud.points, &cells);
        eprintln!(
            "ball m = {samples}: ΣV rel err {err:.2e}, Σs rel err {serr:.2e}, |ΣΓ|/Σs {:.2e}, {gap:?}",
            gamma.norm() / area
        );
        assert!(err < 1e-2 && serr < 2e-2, "m = {samples}: {err:e} {serr:e}");
        assert!(err < previous.max(1e-5));
        previous = err;
    }
}

#[test]
fn jittered_cube_sums_to_one_and_is_thread_independent() {
    let jitter = Layout::Jittered {
        jitter: 0.25,
        seed: 3,
    };
    let (_, cells) = cells_3d(&cube(), 0.125, jitter, 3);
    assert!((cells.total_volume() - 1.0).abs() < 1e-12);
    assert!(cells.volumes.iter().all(|&v| v > 0.0));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (_, serial) = pool.install(|| cells_3d(&cube(), 0.125, jitter, 3));
    assert_eq!(cells, serial);
}

#[test]
fn invalid_samples_are_rejected() {
    let cloud = generate(
        &cube(),
        &CloudSpec {
            spacing: 0.25,
            layout: Layout::Lattice,
            boundary: BoundaryMode::Fitted,
            grading: None,
        },
    )
    .unwrap();
    let nb = find_neighbours(&cloud.points, 0.65, SearchMethod::CellList, false).unwrap();
    assert_eq!(
        voronoi_cells_3d(&cloud.points, &nb, &cube(), 0),
        Err(VolumeError::InvalidSamples(0))
    );
}

/// The unit cube whose signed distance jumps to "far outside" on the slab `0.4 < x < 0.45`
/// inside it: not a distance (not 1-Lipschitz), as a shape whose coordinates lose precision.
#[derive(Debug)]
struct JumpingCube(Cuboid<3>);

impl Sdf<3> for JumpingCube {
    fn distance(&self, x: &Point<3>) -> f64 {
        if x[0] > 0.4 && x[0] < 0.45 {
            1.0
        } else {
            self.0.distance(x)
        }
    }
    fn bounding_box(&self) -> crate::geometry::Aabb<3> {
        self.0.bounding_box()
    }
}

/// A signed distance that jumps across the boundary layer is refused with the place, where it
/// indexed past the nodes before (a panic).
#[test]
fn a_signed_distance_that_jumps_is_refused() {
    let h = 0.125;
    let spec = CloudSpec::uniform(h, Layout::Lattice, BoundaryMode::Fitted);
    let cloud = generate(&cube(), &spec).unwrap();
    let nb = find_neighbours(&cloud.points, 2.6 * h, SearchMethod::CellList, true).unwrap();
    let e = voronoi_cells_3d(&cloud.points, &nb, &JumpingCube(cube()), 2).unwrap_err();
    let VolumeError::DistanceJump { point } = e else {
        panic!("{e:?}")
    };
    assert!(point[0] > 0.3 && point[0] < 0.5, "{point:?}");
}
