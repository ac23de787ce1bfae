//! Tests of the minimal-norm fix of the geometric precondition.

use super::tests2d::{cells_2d, square, weights_of};
use super::tests3d::{cells_3d, cube};
use super::*;
use crate::cloud::{BoundaryMode, Layout};
use crate::geometry::{Ball, Sdf};

const JITTER: Layout = Layout::Jittered {
    jitter: 0.25,
    seed: 11,
};

/// Fixes the weights `(x_b, |Γ_b|, Γ_b/|Γ_b|)` and checks the precondition afterwards; returns
/// (gap before, gap after, relative change `‖s' − s‖/‖s‖`).
fn check_fix<const D: usize>(
    name: &str,
    points: &[Point<D>],
    cells: &VoronoiCells<D>,
) -> (PreconditionGap, PreconditionGap, f64) {
    let (x, s, n) = weights_of(points, cells);
    let v = cells.total_volume();
    let before = precondition_gap(&x, &s, &n, v).unwrap();
    let fixed = fix_boundary_weights(&x, &s, &n, v).unwrap();
    let after = precondition_gap(&x, &fixed, &n, v).unwrap();
    let change = s
        .iter()
        .zip(&fixed)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt()
        / s.iter().map(|a| a * a).sum::<f64>().sqrt();
    let min = fixed.iter().copied().fold(f64::INFINITY, f64::min);
    eprintln!("{name}: before {before:?}, after {after:?}, relative change {change:.2e}, min s' {min:.2e}");
    assert!(
        after.zero_order < 1e-12 && after.first_order < 1e-12,
        "{name}: {after:?}"
    );
    (before, after, change)
}

#[test]
fn fix_on_fitted_and_embedded_2d_clouds() {
    let disk = Ball::new(Point::from([0.5, 0.5]), 0.5).unwrap();
    let domains: [(&str, &dyn Sdf<2>); 2] = [("square", &square()), ("disk", &disk)];
    for (name, domain) in domains {
        for mode in [BoundaryMode::Fitted, BoundaryMode::Embedded] {
            let (cloud, cells) = cells_2d(domain, 0.05, JITTER, mode);
            let (before, _, change) = check_fix(&format!("{name} {mode:?}"), &cloud.points, &cells);
            // The change is of the order of the gap.
            assert!(change < 3.0 * before.first_order.max(before.zero_order) + 1e-14);
        }
    }
}

#[test]
fn fix_on_3d_box_and_ball() {
    let (cloud, cells) = cells_3d(&cube(), 0.125, JITTER, 4);
    let (_, _, change) = check_fix("jittered cube", &cloud.points, &cells);
    assert!(change < 0.1);
    let ball = Ball::new(Point::<3>::repeat(0.5), 0.5).unwrap();
    let (cloud, cells) = cells_3d(&ball, 0.1, Layout::Lattice, 4);
    let (_, _, change) = check_fix("ball", &cloud.points, &cells);
    assert!(change < 0.1);
}

#[test]
fn unreachable_precondition_is_an_error() {
    // All normals along +x: Σ s n = 0 forces Σ s = 0 but Σ s n_y x_y = V cannot hold.
    let x = vec![
        Point::from([0.0, 0.0]),
        Point::from([1.0, 0.0]),
        Point::from([0.0, 1.0]),
    ];
    let n = vec![Point::from([1.0, 0.0]); 3];
    match fix_boundary_weights(&x, &[1.0, 1.0, 1.0], &n, 1.0) {
        Err(VolumeError::InconsistentPrecondition { residual, rank }) => {
            assert!(residual > 0.1 && rank < 6, "{residual} {rank}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        fix_boundary_weights(&x, &[1.0], &n, 1.0),
        Err(VolumeError::LengthMismatch {
            what: "measures",
            ..
        })
    ));
}
