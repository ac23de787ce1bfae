//! Outside sites, boundary points and their weights, and the geometric precondition.

use std::f64::consts::PI;

use super::*;

#[test]
fn continued_lattice_reproduces_the_generator_bit_for_bit() {
    for layout in [Layout::Lattice, jittered(3)] {
        let spec = CloudSpec {
            spacing: 0.05,
            layout,
            boundary: BoundaryMode::Embedded,
            grading: None,
        };
        let cloud = generate(&disk(), &spec).unwrap();
        let inside = sites::continued_sites(&disk(), &spec, 0.1, |phi| phi < 0.0).unwrap();
        assert_eq!(inside, cloud.points, "{layout:?}");
        let outside = lattice_outside_sites(&disk(), &spec, 0.1).unwrap();
        assert!(outside
            .iter()
            .all(|x| (0.0..0.1).contains(&disk().distance(x))));
    }
}

#[test]
fn continued_graded_lattice_reproduces_the_graded_generator() {
    let spec = CloudSpec {
        grading: Some(
            crate::expression::Expression::parse("min(1, 0.25 + 2*abs(x - 0.5))").unwrap(),
        ),
        ..CloudSpec::uniform(0.05, Layout::Lattice, BoundaryMode::Embedded)
    };
    let cloud = generate(&disk(), &spec).unwrap();
    assert!(cloud.node_spacing.as_ref().unwrap().contains(&0.0125));
    let inside = sites::continued_sites(&disk(), &spec, 0.1, |phi| phi < 0.0).unwrap();
    assert_eq!(inside, cloud.points);
    let outside = lattice_outside_sites(&disk(), &spec, 0.1).unwrap();
    assert!(outside
        .iter()
        .all(|x| (0.0..0.1).contains(&disk().distance(x))));
}

/// Prints `|Σ s_b − |∂Ω|| / |∂Ω|`, `|Σ_b Γ_b| / Σ s_b` and the precondition gaps before and
/// after the fix, and checks `Σ s_b = Σ s_i`, the fixed precondition and `s_b ≥ 0`.
fn report<const D: usize>(label: &str, s: &Setup<D>, perimeter: f64, volume: f64) {
    let total = s.raw.total_measure();
    let cells: f64 = s.cells.boundary_measure.iter().sum();
    let gamma: Point<D> = s.raw.boundary_vectors().iter().sum();
    let before = s.raw.precondition_gap(&s.bodies, &s.cells.volumes);
    let after = s.boundary.precondition_gap(&s.bodies, &s.cells.volumes);
    let change = s
        .raw
        .measure
        .iter()
        .zip(&s.boundary.measure)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / s.raw.measure.iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "{label}: N = {}, B = {}, |Σs − |∂Ω||/|∂Ω| = {:.2e} (cells {:.2e}), |ΣV − |Ω||/|Ω| = {:.2e}, \
         |ΣΓ|/Σs = {:.2e}, gap before {before:?}, after {after:?}, max |Δs|/max s = {change:.2e}, \
         min s after = {:.2e}",
        s.cloud.len(),
        s.raw.len(),
        (total - perimeter).abs() / perimeter,
        (cells - perimeter).abs() / perimeter,
        (s.cells.total_volume() - volume).abs() / volume,
        gamma.norm() / total,
        s.boundary.measure.iter().cloned().fold(f64::INFINITY, f64::min),
    );
    assert!(
        (total - cells).abs() <= 1e-12 * cells,
        "{label}: Σ s_b = Σ s_i"
    );
    assert!(
        after.zero_order < 1e-12 && after.first_order < 1e-12,
        "{label}: {after:?}"
    );
    assert!(s.raw.measure.iter().all(|&m| m >= 0.0));
    // Every node whose cell touches ∂Ω carries boundary points, and only those.
    let offsets = s.raw.offsets(s.cloud.len());
    for (i, &m) in s.cells.boundary_measure.iter().enumerate() {
        assert_eq!(m > 0.0, offsets[i + 1] > offsets[i], "{label}: node {i}");
    }
    assert!(s.raw.normal.iter().all(|n| (n.norm() - 1.0).abs() < 1e-12));
}

#[test]
fn disk_boundary_measure_and_precondition() {
    for (h, seed) in [(0.04, 1), (0.02, 2)] {
        let s = setup_2d(&disk(), h, seed);
        report(
            &format!("disk h = {h}"),
            &s,
            2.0 * PI * 0.38,
            PI * 0.38 * 0.38,
        );
        for x in &s.raw.position {
            assert!(disk().distance(x).abs() < 1e-12);
        }
        let gap = s.raw.precondition_gap(&s.bodies, &s.cells.volumes);
        assert!(gap.zero_order < 0.05 && gap.first_order < 0.05, "{gap:?}");
    }
}

#[test]
fn plate_with_hole_boundary_measure_and_precondition() {
    let s = setup_2d(&plate(), 0.04, 5);
    report("plate", &s, 6.0 + PI / 2.0, 2.0 - PI / 16.0);
}

#[test]
fn ball_boundary_measure_and_precondition() {
    let s = setup_3d(&ball(), 0.1, 6, 4);
    report("ball", &s, PI, PI / 6.0);
    let total = s.raw.total_measure();
    assert!((total - PI).abs() < 0.02 * PI, "Σ s_b = {total}");
}
