//! Tests of the 2D Voronoi cells: lattice values, exact totals on straight and curved domains.

use std::f64::consts::PI;

use super::*;
use crate::cloud::{generate, BoundaryMode, CloudSpec, Layout, NodeKind, PointCloud};
use crate::geometry::{Ball, Cuboid, Difference, Sdf, Shape};
use crate::neighbours::{find_neighbours, SearchMethod};

pub(super) fn square() -> Cuboid<2> {
    Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap()
}

fn disk() -> Ball<2> {
    Ball::new(Point::from([0.5, 0.5]), 0.5).unwrap()
}

/// `[0, 2] × [0, 1]` minus the disk of radius 0.25 at `(1, 0.5)`; area `2 − π/16`.
fn plate() -> Difference<2> {
    Difference::new(
        Box::new(Cuboid::new(Point::from([0.0, 0.0]), Point::from([2.0, 1.0])).unwrap())
            as Shape<2>,
        Box::new(Ball::new(Point::from([1.0, 0.5]), 0.25).unwrap()),
    )
    .unwrap()
}

pub(super) fn cells_2d(
    domain: &dyn Sdf<2>,
    h: f64,
    layout: Layout,
    boundary: BoundaryMode,
) -> (PointCloud<2>, VoronoiCells<2>) {
    let spec = CloudSpec {
        spacing: h,
        layout,
        boundary,
        grading: None,
    };
    let cloud = generate(domain, &spec).unwrap();
    // Jittered embedded clouds need H = 3h for certification (see `voronoi_cells_2d`).
    let support = match (layout, boundary) {
        (Layout::Jittered { .. }, BoundaryMode::Embedded) => 3.0 * h,
        _ => 2.6 * h,
    };
    let nb = find_neighbours(&cloud.points, support, SearchMethod::CellList, true).unwrap();
    let cells = voronoi_cells_2d(&cloud.points, &nb, domain).unwrap();
    (cloud, cells)
}

const JITTER: Layout = Layout::Jittered {
    jitter: 0.25,
    seed: 7,
};

#[test]
fn fitted_lattice_square_has_exact_cells() {
    let h = 0.1;
    let (cloud, cells) = cells_2d(&square(), h, Layout::Lattice, BoundaryMode::Fitted);
    for (i, p) in cloud.points.iter().enumerate() {
        let on_x = p[0].abs() < 1e-12 || (p[0] - 1.0).abs() < 1e-12;
        let on_y = p[1].abs() < 1e-12 || (p[1] - 1.0).abs() < 1e-12;
        let (v, s) = match (on_x, on_y) {
            (true, true) => (h * h / 4.0, h),
            (true, false) | (false, true) => (h * h / 2.0, h),
            (false, false) => (h * h, 0.0),
        };
        assert!((cells.volumes[i] - v).abs() < 1e-15, "node {i} at {p:?}");
        assert!((cells.boundary_measure[i] - s).abs() < 1e-15, "node {i}");
        assert_eq!(cloud.kinds[i] == NodeKind::Boundary, s > 0.0);
    }
    assert!((cells.total_volume() - 1.0).abs() < 1e-12);
    let gamma: Point<2> = cells.boundary.iter().sum();
    assert!(gamma.norm() < 1e-14, "{gamma:?}");
    let gap = gap_of(&cloud.points, &cells);
    eprintln!("fitted lattice square: precondition gap {gap:?}");
    assert!(gap.zero_order < 1e-14 && gap.first_order < 1e-14);
}

/// The precondition gap of `Γ_i` at `x_i`, with `s = |Γ_i|`, over the nodes with `Γ_i ≠ 0`.
pub(super) fn gap_of<const D: usize>(
    points: &[Point<D>],
    cells: &VoronoiCells<D>,
) -> PreconditionGap {
    let (x, s, n) = weights_of(points, cells);
    precondition_gap(&x, &s, &n, cells.total_volume()).unwrap()
}

/// `(x_b, |Γ_b|, Γ_b/|Γ_b|)` over the nodes with `Γ_b ≠ 0`.
pub(super) fn weights_of<const D: usize>(
    points: &[Point<D>],
    cells: &VoronoiCells<D>,
) -> (Vec<Point<D>>, Vec<f64>, Vec<Point<D>>) {
    let b: Vec<usize> = (0..points.len())
        .filter(|&i| cells.boundary[i].norm() > 0.0)
        .collect();
    (
        b.iter().map(|&i| points[i]).collect(),
        b.iter().map(|&i| cells.boundary[i].norm()).collect(),
        b.iter().map(|&i| cells.boundary[i].normalize()).collect(),
    )
}

#[test]
fn jittered_and_embedded_squares_sum_to_one() {
    for mode in [BoundaryMode::Fitted, BoundaryMode::Embedded] {
        for layout in [Layout::Lattice, JITTER] {
            let (cloud, cells) = cells_2d(&square(), 0.05, layout, mode);
            let err = (cells.total_volume() - 1.0).abs();
            let length: f64 = cells.boundary_measure.iter().sum();
            let gamma: Point<2> = cells.boundary.iter().sum();
            let gap = gap_of(&cloud.points, &cells);
            eprintln!(
                "square {mode:?} {layout:?}: |ΣV − 1| = {err:.2e}, |Σs − 4| = {:.2e}, {gap:?}",
                (length - 4.0).abs()
            );
            assert!(err < 1e-12, "{mode:?} {layout:?}: {err:e}");
            assert!((length - 4.0).abs() < 1e-12);
            assert!(gamma.norm() < 1e-13);
            assert!(cells.volumes.iter().all(|&v| v > 0.0));
        }
    }
}

#[test]
fn curved_domains_match_the_exact_area() {
    let cases: [(&str, Box<dyn Sdf<2>>, f64, f64); 2] = [
        ("disk", Box::new(disk()), PI / 4.0, PI),
        ("plate", Box::new(plate()), 2.0 - PI / 16.0, 6.0 + PI / 2.0),
    ];
    for (name, domain, area, perimeter) in &cases {
        for mode in [BoundaryMode::Fitted, BoundaryMode::Embedded] {
            for layout in [Layout::Lattice, JITTER] {
                let (cloud, cells) = cells_2d(domain.as_ref(), 0.04, layout, mode);
                let err = (cells.total_volume() - area).abs() / area;
                let length: f64 = cells.boundary_measure.iter().sum();
                let lerr = (length - perimeter).abs() / perimeter;
                let gamma: Point<2> = cells.boundary.iter().sum();
                let gap = gap_of(&cloud.points, &cells);
                eprintln!(
                    "{name} {mode:?} {layout:?}: ΣV rel err {err:.2e}, Σs rel err {lerr:.2e}, \
                     |ΣΓ| {:.2e}, {gap:?}",
                    gamma.norm()
                );
                assert!(err < 1e-10, "{name} {mode:?}: {err:e}");
                assert!(lerr < 1e-10, "{name} {mode:?}: {lerr:e}");
                assert!(gamma.norm() < 1e-12);
                assert!(cells.volumes.iter().all(|&v| v > 0.0));
            }
        }
    }
}

#[test]
fn embedded_cells_are_clipped_and_boundary_free_inside() {
    let (cloud, cells) = cells_2d(&disk(), 0.05, Layout::Lattice, BoundaryMode::Embedded);
    let d = disk();
    for (i, p) in cloud.points.iter().enumerate() {
        // A node deeper than one cell diagonal has a full lattice cell and no boundary.
        if d.distance(p) < -0.05 {
            assert!((cells.volumes[i] - 0.0025).abs() < 1e-15);
            assert_eq!(cells.boundary_measure[i], 0.0);
        }
    }
    assert!(!cells.boundary_nodes().is_empty());
}

#[test]
fn too_small_a_stencil_is_reported() {
    // H = 1.1 h: only the four axis neighbours, ρ = h, but the cell corners are at h/√2 > h/2.
    let h = 0.1;
    let cloud = generate(
        &square(),
        &CloudSpec {
            spacing: h,
            layout: Layout::Lattice,
            boundary: BoundaryMode::Fitted,
            grading: None,
        },
    )
    .unwrap();
    let nb = find_neighbours(&cloud.points, 1.1 * h, SearchMethod::CellList, false).unwrap();
    match voronoi_cells_2d(&cloud.points, &nb, &square()) {
        Err(VolumeError::UncertifiedCell {
            distance, limit, ..
        }) => assert!(distance >= limit && (limit - 0.5 * h).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    let short = &cloud.points[..3];
    assert!(matches!(
        voronoi_cells_2d(short, &nb, &square()),
        Err(VolumeError::LengthMismatch { .. })
    ));
}

#[test]
fn parallel_equals_serial() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (_, par) = cells_2d(&plate(), 0.05, JITTER, BoundaryMode::Embedded);
    let (_, ser) = pool.install(|| cells_2d(&plate(), 0.05, JITTER, BoundaryMode::Embedded));
    assert_eq!(par, ser);
}
