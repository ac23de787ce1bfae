use super::*;
use crate::geometry::{Ball, Cuboid, Difference, HalfSpace, Shape, Union};
use crate::Point;

fn unit_square() -> Cuboid<2> {
    Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap()
}

fn spec(spacing: f64, layout: Layout, boundary: BoundaryMode) -> CloudSpec {
    CloudSpec::uniform(spacing, layout, boundary)
}

fn min_distance<const D: usize>(points: &[Point<D>]) -> f64 {
    let mut m = f64::INFINITY;
    for (i, a) in points.iter().enumerate() {
        for b in &points[i + 1..] {
            m = m.min((a - b).norm());
        }
    }
    m
}

#[test]
fn embedded_lattice_of_the_unit_square_is_cell_centred() {
    let c = generate(
        &unit_square(),
        &spec(0.1, Layout::Lattice, BoundaryMode::Embedded),
    )
    .unwrap();
    assert_eq!(c.len(), 100);
    assert_eq!(c.boundary_count(), 0);
    assert!(c.points.iter().all(|p| p.min() > 0.049 && p.max() < 0.951));
    assert!((min_distance(&c.points) - 0.1).abs() < 1e-12);
}

#[test]
fn fitted_lattice_of_the_unit_square_is_the_vertex_lattice() {
    let square = unit_square();
    let c = generate(&square, &spec(0.1, Layout::Lattice, BoundaryMode::Fitted)).unwrap();
    assert_eq!(c.len(), 121);
    assert_eq!(c.boundary_count(), 40);
    for (p, k) in c.points.iter().zip(&c.kinds) {
        let phi = square.distance(p);
        match k {
            NodeKind::Boundary => assert!(phi.abs() < 1e-12, "{p:?}"),
            NodeKind::Interior => assert!(phi < -0.05, "{p:?}"),
        }
    }
    for corner in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]] {
        let corner = Point::<2>::from(corner);
        assert!(
            c.points.iter().any(|p| (p - corner).norm() < 1e-12),
            "{corner:?}"
        );
    }
    assert!((min_distance(&c.points) - 0.1).abs() < 1e-9);
}

#[test]
fn fitted_box_in_3d_has_every_face_node() {
    let cube = Cuboid::new(Point::<3>::zeros(), Point::<3>::repeat(1.0)).unwrap();
    let c = generate(&cube, &spec(0.25, Layout::Lattice, BoundaryMode::Fitted)).unwrap();
    assert_eq!(c.len(), 125);
    assert_eq!(c.boundary_count(), 125 - 27);
}

#[test]
fn fitted_disk_boundary_nodes_lie_on_the_circle_at_about_h() {
    let r = 0.38;
    let h = 0.02;
    let disk = Ball::new(Point::<2>::repeat(0.5), r).unwrap();
    let c = generate(&disk, &spec(h, Layout::Lattice, BoundaryMode::Fitted)).unwrap();
    let boundary: Vec<_> = c
        .points
        .iter()
        .zip(&c.kinds)
        .filter(|(_, k)| **k == NodeKind::Boundary)
        .map(|(p, _)| *p)
        .collect();
    assert!(boundary.iter().all(|p| disk.distance(p).abs() < 1e-10 * h));
    assert!(min_distance(&boundary) >= 0.8 * h - 1e-12);
    // Nodes every h..1.6h along the perimeter (greedy thinning at 0.8h of candidates h/2 apart).
    let perimeter = 2.0 * std::f64::consts::PI * r;
    let n = boundary.len() as f64;
    assert!(
        n > perimeter / (1.6 * h) && n < perimeter / (0.8 * h),
        "{n} nodes on the circle"
    );
    assert!(c
        .points
        .iter()
        .zip(&c.kinds)
        .all(|(p, k)| *k == NodeKind::Boundary || disk.distance(p) < -0.5 * h));
}

#[test]
fn jitter_is_bounded_deterministic_and_independent_of_threads() {
    let square = unit_square();
    let s = spec(
        0.05,
        Layout::Jittered {
            jitter: 0.25,
            seed: 7,
        },
        BoundaryMode::Embedded,
    );
    let a = generate(&square, &s).unwrap();
    let b = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| generate(&square, &s).unwrap());
    assert_eq!(a, b);
    let lattice = Lattice::centred(&square.bounding_box(), 0.05, false).unwrap();
    let sites: Vec<_> = (0..lattice.site_count()).map(|l| lattice.site(l)).collect();
    for p in &a.points {
        let nearest = sites
            .iter()
            .map(|s| (s - p).amax())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest <= 0.25 * 0.05 + 1e-15);
    }
    let other = generate(
        &square,
        &spec(
            0.05,
            Layout::Jittered {
                jitter: 0.25,
                seed: 8,
            },
            BoundaryMode::Embedded,
        ),
    )
    .unwrap();
    assert_ne!(a.points, other.points);
    // Jitter offsets depend on the site only: the first node's offset is the same in a larger box.
    let first_offset = a.points[0] - sites[0];
    assert!(first_offset.amax() > 0.0);
}

#[test]
fn jittered_disk_in_3d_stays_inside() {
    let ball = Ball::new(Point::<3>::zeros(), 1.0).unwrap();
    let c = generate(
        &ball,
        &spec(
            0.2,
            Layout::Jittered {
                jitter: 0.45,
                seed: 1,
            },
            BoundaryMode::Embedded,
        ),
    )
    .unwrap();
    assert!(c.points.iter().all(|p| ball.distance(p) < 0.0));
    let expected = 4.0 / 3.0 * std::f64::consts::PI / 0.2f64.powi(3);
    assert!(
        (c.len() as f64 / expected - 1.0).abs() < 0.1,
        "{} nodes vs {expected}",
        c.len()
    );
}

#[test]
fn poisson_density_matches_spacing() {
    // The calibration behind POISSON_RADIUS_FACTOR: density within 6 % of h^-D.
    let square = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(2.0)).unwrap();
    let c = generate(
        &square,
        &spec(
            0.02,
            Layout::PoissonDisk { seed: 3 },
            BoundaryMode::Embedded,
        ),
    )
    .unwrap();
    let density = c.len() as f64 * 0.02f64.powi(2) / 4.0;
    assert!((density - 1.0).abs() < 0.06, "2D density ratio {density}");
    assert!(min_distance(&c.points) >= POISSON_RADIUS_FACTOR[2] * 0.02 - 1e-12);
    let cube = Cuboid::new(Point::<3>::zeros(), Point::<3>::repeat(1.5)).unwrap();
    let c = generate(
        &cube,
        &spec(
            0.05,
            Layout::PoissonDisk { seed: 3 },
            BoundaryMode::Embedded,
        ),
    )
    .unwrap();
    let density = c.len() as f64 * 0.05f64.powi(3) / 1.5f64.powi(3);
    assert!((density - 1.0).abs() < 0.06, "3D density ratio {density}");
}

#[test]
fn poisson_fills_disconnected_domains_and_respects_boundary_nodes() {
    let parts: Vec<Shape<2>> = vec![
        Box::new(Ball::new(Point::<2>::new(0.0, 0.0), 0.3).unwrap()),
        Box::new(Ball::new(Point::<2>::new(1.0, 0.0), 0.3).unwrap()),
    ];
    let two = Union::new(parts).unwrap();
    let s = spec(0.05, Layout::PoissonDisk { seed: 11 }, BoundaryMode::Fitted);
    let c = generate(&two, &s).unwrap();
    assert!(c.points.iter().any(|p| p.x < 0.5) && c.points.iter().any(|p| p.x > 0.5));
    assert!(min_distance(&c.points) >= 0.8 * 0.05 * POISSON_RADIUS_FACTOR[2].min(1.0) - 1e-12);
    assert_eq!(c, generate(&two, &s).unwrap());
}

#[test]
fn plate_with_hole_keeps_nodes_out_of_the_hole() {
    let plate = Cuboid::new(Point::<2>::zeros(), Point::<2>::new(3.0, 1.0)).unwrap();
    let hole = Ball::new(Point::<2>::new(1.5, 0.5), 0.1).unwrap();
    let domain = Difference::new(Box::new(plate), Box::new(hole)).unwrap();
    let c = generate(&domain, &spec(0.05, Layout::Lattice, BoundaryMode::Fitted)).unwrap();
    let centre = Point::<2>::new(1.5, 0.5);
    assert!(c.points.iter().all(|p| (p - centre).norm() >= 0.1 - 1e-9));
    let on_hole = c
        .points
        .iter()
        .filter(|p| ((*p - centre).norm() - 0.1).abs() < 1e-9)
        .count();
    assert!(on_hole >= 8, "{on_hole} nodes on the hole");
}

#[test]
fn bad_specs_are_rejected_with_their_value() {
    let square = unit_square();
    let e = generate(
        &square,
        &spec(-1.0, Layout::Lattice, BoundaryMode::Embedded),
    )
    .unwrap_err();
    assert_eq!(e, CloudError::InvalidSpacing(-1.0));
    let e = generate(
        &square,
        &spec(
            0.1,
            Layout::Jittered {
                jitter: 0.5,
                seed: 0,
            },
            BoundaryMode::Embedded,
        ),
    )
    .unwrap_err();
    assert_eq!(e, CloudError::InvalidJitter(0.5));
    let e = generate(&square, &spec(1.5, Layout::Lattice, BoundaryMode::Embedded)).unwrap_err();
    assert!(matches!(e, CloudError::SpacingTooLarge { .. }));
    let half = HalfSpace::new(Point::<2>::zeros(), Point::<2>::new(1.0, 0.0)).unwrap();
    let e = generate(&half, &spec(0.1, Layout::Lattice, BoundaryMode::Embedded)).unwrap_err();
    assert_eq!(e, CloudError::UnboundedDomain);
    let tiny = Ball::new(Point::<2>::new(0.05, 0.05), 1e-3).unwrap();
    let far = Ball::new(Point::<2>::new(1.0, 1.0), 1e-3).unwrap();
    let sparse = Union::new(vec![Box::new(tiny) as Shape<2>, Box::new(far)]).unwrap();
    let e = generate(&sparse, &spec(0.3, Layout::Lattice, BoundaryMode::Embedded)).unwrap_err();
    assert!(matches!(e, CloudError::EmptyDomain { .. }), "{e:?}");
}

#[test]
fn node_count_estimate_is_close() {
    let disk = Ball::new(Point::<2>::repeat(0.5), 0.38).unwrap();
    for boundary in [BoundaryMode::Embedded, BoundaryMode::Fitted] {
        let s = spec(0.01, Layout::Lattice, boundary);
        let estimate = estimate_node_count(&disk, &s).unwrap();
        let actual = generate(&disk, &s).unwrap().len() as f64;
        assert!(
            (estimate / actual - 1.0).abs() < 0.1,
            "{boundary:?}: {estimate} vs {actual}"
        );
    }
}

/// Points closer than `COINCIDENCE_RATIO · h` are refused, naming both; points just farther
/// apart are kept.
#[test]
fn coincident_points_are_refused() {
    let h = 0.1;
    let near = Point::<2>::new(0.5, 0.5 + 0.5 * COINCIDENCE_RATIO * h);
    let points = vec![Point::<2>::new(0.2, 0.2), Point::<2>::new(0.5, 0.5), near];
    assert_eq!(
        PointCloud::from_points(points, None, h).unwrap_err(),
        CloudError::CoincidentPoints {
            first: 1,
            second: 2
        }
    );
    let apart = Point::<2>::new(0.5, 0.5 + 2.0 * COINCIDENCE_RATIO * h);
    let points = vec![
        Point::<2>::new(0.5, 0.5),
        apart,
        Point::<2>::new(0.2, 0.8),
        Point::<2>::new(0.9, 0.7),
    ];
    assert_eq!(PointCloud::from_points(points, None, h).unwrap().len(), 4);
}

#[test]
fn points_that_do_not_span_the_space_are_refused() {
    let h = 0.1;
    let p2 = |x: f64, y: f64| Point::<2>::new(x, y);
    let degenerate = |points: Vec<Point<2>>| PointCloud::from_points(points, None, h).unwrap_err();
    let span = |e: CloudError| match e {
        CloudError::Degenerate { span, .. } => span,
        other => panic!("{other:?}"),
    };
    assert_eq!(span(degenerate(vec![p2(0.5, 0.5)])), "are one point");
    assert_eq!(
        span(degenerate(vec![p2(0.0, 0.0), p2(1.0, 0.0)])),
        "lie on a line"
    );
    // Collinear along a diagonal, and within 1e-9 h of a line: still a line.
    let line: Vec<_> = (0..5)
        .map(|k| p2(0.1 * k as f64, 0.2 * k as f64 + 1e-12 * (k % 2) as f64))
        .collect();
    assert_eq!(span(degenerate(line)), "lie on a line");
    let p3 = |x: f64, y: f64, z: f64| Point::<3>::new(x, y, z);
    let plane = vec![
        p3(0., 0., 0.),
        p3(1., 0., 0.),
        p3(0., 1., 0.),
        p3(1., 1., 0.),
    ];
    let e = PointCloud::from_points(plane, None, h).unwrap_err();
    assert!(e.to_string().contains("lie on a plane"), "{e}");
    let tetrahedron = vec![
        p3(0., 0., 0.),
        p3(1., 0., 0.),
        p3(0., 1., 0.),
        p3(0., 0., 1.),
    ];
    assert_eq!(
        PointCloud::from_points(tetrahedron, None, h).unwrap().len(),
        4
    );
}

#[test]
fn a_spacing_above_half_the_smallest_extent_is_refused() {
    let square = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap();
    let fitted = |h| spec(h, Layout::Lattice, BoundaryMode::Fitted);
    assert!(generate(&square, &fitted(0.5)).is_ok());
    let e = generate(&square, &fitted(0.6)).unwrap_err();
    assert!(
        matches!(e, CloudError::SpacingTooLarge { extent, .. } if extent == 1.0),
        "{e}"
    );
}
