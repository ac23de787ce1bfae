//! Quadratic consistency: MLS2 is exact on quadratic fields, the linear gradients are not.

use super::*;

/// `q(x) = c + b·x + xᵀ Q x` with a full symmetric `Q`, and its gradient `b + 2 Q x`.
fn quadratic<const D: usize>() -> (impl Fn(&Point<D>) -> f64, impl Fn(&Point<D>) -> Point<D>) {
    let b = Point::<D>::from_fn(|k, _| 0.5 - k as f64);
    let q = nalgebra::SMatrix::<f64, D, D>::from_fn(|r, c| 1.0 + (r + 2 * c) as f64 * 0.7);
    let q = (q + q.transpose()) * 0.5;
    let value = move |x: &Point<D>| 0.3 + b.dot(x) + x.dot(&(q * x));
    let gradient = move |x: &Point<D>| b + q * x * 2.0;
    (value, gradient)
}

/// The largest `|∇_i q − ∇q(x_i)|`, relative to the largest `|∇q(x_i)|`.
fn worst_quadratic_error<const D: usize>(setup: &Setup<D>, kind: GradientKind) -> f64 {
    let (value, gradient) = quadratic::<D>();
    let points = &setup.cloud.points;
    let u: Vec<f64> = points.iter().map(&value).collect();
    let got = setup.gradient(kind).apply(&setup.neighbours, &u);
    let scale = points
        .iter()
        .map(|x| gradient(x).norm())
        .fold(0.0, f64::max);
    points
        .iter()
        .zip(&got)
        .map(|(x, g)| (g - gradient(x)).norm() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn mls2_is_exact_on_quadratic_fields_and_the_linear_gradients_are_not() {
    for seed in [1, 2] {
        for boundary in [BoundaryMode::Embedded, BoundaryMode::Fitted] {
            let s = Setup::<2>::unit_box(0.05, jittered(seed), boundary, Volumes::Shepard);
            let label = format!("2D seed {seed} {boundary:?}");
            let mls2 = worst_quadratic_error(&s, GradientKind::Mls2);
            assert!(mls2 <= 1e-10, "{label}: {mls2:e}");
            for kind in [GradientKind::Rsph1, GradientKind::Mls] {
                // A one-sided stencil at the boundary misses the curvature by O(h).
                let linear = worst_quadratic_error(&s, kind);
                assert!(linear > 1e-2, "{label} {kind}: {linear:e}");
            }
        }
    }
    let s = Setup::<3>::unit_box(0.125, jittered(4), BoundaryMode::Fitted, Volumes::Shepard);
    let mls2 = worst_quadratic_error(&s, GradientKind::Mls2);
    assert!(mls2 <= 1e-10, "3D: {mls2:e}");
    assert!(worst_quadratic_error(&s, GradientKind::Rsph1) > 1e-2);
}
