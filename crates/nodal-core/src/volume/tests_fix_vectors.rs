//! Tests of the relative fix of nodal boundary vectors to the geometric precondition.

use nalgebra::Matrix2;

use super::tests2d::{cells_2d, square};
use super::*;
use crate::cloud::{BoundaryMode, Layout};

/// `(x_j, Γ_j, V)` of a jittered fitted square whose Voronoi boundary weights already meet
/// the precondition (fixed by [`fix_boundary_weights`]); interior nodes carry `Γ_j = 0`.
fn square_meeting_the_precondition() -> (Vec<Point<2>>, Vec<Point<2>>, f64) {
    let layout = Layout::Jittered {
        jitter: 0.25,
        seed: 3,
    };
    let (cloud, cells) = cells_2d(&square(), 0.05, layout, BoundaryMode::Fitted);
    let carriers: Vec<usize> = (0..cloud.points.len())
        .filter(|&i| cells.boundary[i].norm() > 0.0)
        .collect();
    let x: Vec<Point<2>> = carriers.iter().map(|&i| cloud.points[i]).collect();
    let s: Vec<f64> = carriers.iter().map(|&i| cells.boundary[i].norm()).collect();
    let n: Vec<Point<2>> = carriers
        .iter()
        .map(|&i| cells.boundary[i].normalize())
        .collect();
    let v = cells.total_volume();
    let s = fix_boundary_weights(&x, &s, &n, v).unwrap();
    let mut gamma = vec![Point::<2>::zeros(); cloud.points.len()];
    for (k, &i) in carriers.iter().enumerate() {
        gamma[i] = n[k] * s[k];
    }
    (cloud.points, gamma, v)
}

/// `(|Σ Γ| / Σ |Γ|, ‖Σ Γ ⊗ x − V I‖_F / V)`.
fn gap(x: &[Point<2>], gamma: &[Point<2>], volume: f64) -> (f64, f64) {
    let sum: Point<2> = gamma.iter().sum();
    let size: f64 = gamma.iter().map(|g| g.norm()).sum();
    let moment = x
        .iter()
        .zip(gamma)
        .fold(Matrix2::zeros(), |m, (x, g)| m + g * x.transpose());
    (
        sum.norm() / size,
        (moment - Matrix2::identity() * volume).norm() / volume,
    )
}

/// `cof(A) = det(A) A⁻ᵀ` of an invertible 2 × 2 matrix.
fn cofactor(a: &Matrix2<f64>) -> Matrix2<f64> {
    Matrix2::new(a[(1, 1)], -a[(1, 0)], -a[(0, 1)], a[(0, 0)])
}

#[test]
fn vectors_carried_by_an_affine_map_are_left_as_they_are() {
    let (x, gamma, v) = square_meeting_the_precondition();
    let f = Matrix2::new(1.4, 0.3, -0.2, 0.8);
    let moved: Vec<Point<2>> = x.iter().map(|x| f * x + Point::from([2.0, -1.0])).collect();
    let carried: Vec<Point<2>> = gamma.iter().map(|g| cofactor(&f) * g).collect();
    let fixed =
        fix_boundary_vectors(&moved, &carried, &vec![0; x.len()], &[f.determinant() * v]).unwrap();
    let change = fixed
        .iter()
        .zip(&carried)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    let largest = carried.iter().map(|g| g.norm()).fold(0.0, f64::max);
    assert!(change < 1e-12 * largest, "changed by {change:.3e}");
}

#[test]
fn vectors_carried_by_a_curved_map_are_fixed_by_a_small_relative_change() {
    let (x, gamma, v) = square_meeting_the_precondition();
    // φ(x) = (x + a x² y², y + b x³): Nanson's formula at the nodes with the exact gradient of
    // φ, and the volume φ maps the square to, ∫ det ∇φ = 1 + a/3 − 3ab/5.
    let (a, b) = (0.3, 0.2);
    let gradient = |p: &Point<2>| {
        Matrix2::new(
            1.0 + 2.0 * a * p.x * p.y * p.y,
            2.0 * a * p.x * p.x * p.y,
            3.0 * b * p.x * p.x,
            1.0,
        )
    };
    let moved: Vec<Point<2>> = x
        .iter()
        .map(|p| Point::from([p.x + a * (p.x * p.y).powi(2), p.y + b * p.x.powi(3)]))
        .collect();
    let carried: Vec<Point<2>> = x
        .iter()
        .zip(&gamma)
        .map(|(p, g)| cofactor(&gradient(p)) * g)
        .collect();
    let v = v * (1.0 + a / 3.0 - 0.6 * a * b);
    let before = gap(&moved, &carried, v);
    let fixed = fix_boundary_vectors(&moved, &carried, &vec![0; x.len()], &[v]).unwrap();
    let after = gap(&moved, &fixed, v);
    eprintln!("curved map: gap {before:?} → {after:?}");
    assert!(
        before.0 > 1e-4 || before.1 > 1e-4,
        "the map should open a gap: {before:?}"
    );
    assert!(after.0 < 1e-13 && after.1 < 1e-13, "{before:?} → {after:?}");
    for (g, h) in carried.iter().zip(&fixed) {
        assert!((h - g).norm() <= 0.05 * g.norm(), "{g} → {h}");
    }
}

#[test]
fn each_body_meets_its_own_precondition() {
    let (x, gamma, v) = square_meeting_the_precondition();
    let n = x.len();
    let shifted: Vec<Point<2>> = x
        .iter()
        .map(|p| p * 2.0 + Point::from([5.0, 0.0]))
        .collect();
    let positions: Vec<Point<2>> = x.iter().chain(&shifted).copied().collect();
    // The second body's vectors are those of a square twice the size, 10 % too long: they
    // must shrink, the first body's must not move.
    let vectors: Vec<Point<2>> = gamma
        .iter()
        .copied()
        .chain(gamma.iter().map(|g| g * 2.2))
        .collect();
    let bodies: Vec<u32> = (0..2 * n).map(|i| u32::from(i >= n)).collect();
    let fixed = fix_boundary_vectors(&positions, &vectors, &bodies, &[v, 4.0 * v]).unwrap();
    let first = gap(&positions[..n], &fixed[..n], v);
    let second = gap(&positions[n..], &fixed[n..], 4.0 * v);
    assert!(first.0 < 1e-13 && first.1 < 1e-13, "{first:?}");
    for (g, h) in gamma.iter().zip(&fixed[..n]) {
        assert!((h - g).norm() <= 1e-12 * g.norm().max(1.0), "{g} → {h}");
    }
    assert!(second.0 < 1e-13 && second.1 < 1e-13, "{second:?}");
    for (g, h) in vectors[n..].iter().zip(&fixed[n..]) {
        assert!((h - g).norm() <= 0.15 * g.norm(), "{g} → {h}");
    }
}

#[test]
fn a_flat_boundary_and_mismatched_lengths_are_errors() {
    let x = vec![Point::from([0.0, 0.0]), Point::from([1.0, 0.0])];
    let gamma = vec![Point::from([0.0, -1.0]), Point::from([0.0, 1.0])];
    assert_eq!(
        fix_boundary_vectors(&x, &gamma, &[0, 0], &[1.0]),
        Err(VolumeError::FlatBoundary { body: 0 })
    );
    assert!(matches!(
        fix_boundary_vectors(&x, &gamma[..1], &[0, 0], &[1.0]),
        Err(VolumeError::LengthMismatch { .. })
    ));
    assert!(matches!(
        fix_boundary_vectors(&x, &gamma, &[0, 1], &[1.0]),
        Err(VolumeError::LengthMismatch { .. })
    ));
}
