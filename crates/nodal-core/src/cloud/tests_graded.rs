//! Graded lattices: the spacing follows `h(x)`, the cloud is deterministic and inside, a unit
//! grading is the lattice, and bad gradings are refused.

use std::f64::consts::SQRT_2;

use super::*;
use crate::geometry::{Ball, Cuboid, Difference};

fn graded(spacing: f64, grading: &str) -> CloudSpec {
    CloudSpec {
        grading: Some(Expression::parse(grading).unwrap()),
        ..CloudSpec::uniform(spacing, Layout::Lattice, BoundaryMode::Embedded)
    }
}

/// The unit square minus a disk of radius 0.2 at the origin.
fn plate() -> Difference<2> {
    let square = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap();
    let hole = Ball::new(Point::<2>::zeros(), 0.2).unwrap();
    Difference::new(Box::new(square), Box::new(hole)).unwrap()
}

/// `h(x)/h` of the tests: 1/8 on the hole, growing linearly to 1.
const GRADING: &str = "min(1, 0.125 + 1.5*max(sqrt(x^2 + y^2) - 0.2, 0))";

#[test]
fn a_unit_grading_is_the_lattice_bit_for_bit() {
    let domain = plate();
    let lattice = generate(&domain, &spec_uniform(0.05)).unwrap();
    let unit = generate(&domain, &graded(0.05, "1")).unwrap();
    assert_eq!(unit.points, lattice.points);
    assert_eq!(unit.node_spacing, Some(vec![0.05; lattice.len()]));
}

fn spec_uniform(h: f64) -> CloudSpec {
    CloudSpec::uniform(h, Layout::Lattice, BoundaryMode::Embedded)
}

/// Every leaf's edge is `h(x_i)` rounded to the nearest `h/2^ℓ` in log scale,
/// `h_i ≤ √2 h(x_i)`, and `h_i > h(x_i)/√2` up to the change of `h` between the leaf's centre
/// and its parent's (10 % here, `|∇h| = 0.15`, `h_i/√2` apart); the nearest other node is between `h_i/2` and `h_i` away
/// (a level jump halves or doubles the spacing across it); the node count is within 10 % of
/// `∫_Ω h(x)^{−2} dx` and of [`estimate_node_count`].
#[test]
fn the_spacing_follows_the_field() {
    let domain = plate();
    let spec = graded(0.1, GRADING);
    let cloud = generate(&domain, &spec).unwrap();
    let field = spec.spacing_field().unwrap();
    let spacings = cloud.node_spacing.as_ref().unwrap();
    for (x, &hi) in cloud.points.iter().zip(spacings) {
        let h = field.at(x).unwrap().min(0.1);
        assert!(
            hi > h / (1.1 * SQRT_2) && hi <= SQRT_2 * h,
            "{x:?}: {hi} for {h}"
        );
        let nearest = cloud
            .points
            .iter()
            .filter(|y| *y != x)
            .map(|y| (y - x).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest >= 0.5 * hi - 1e-12 && nearest <= hi + 1e-12,
            "{x:?}: nearest {nearest}, h_i {hi}"
        );
    }
    let n = 400;
    let mut integral = 0.0;
    for a in 0..n {
        for b in 0..n {
            let x = Point::<2>::from([(a as f64 + 0.5) / n as f64, (b as f64 + 0.5) / n as f64]);
            if domain.distance(&x) < 0.0 {
                integral += field.at(&x).unwrap().min(0.1).powi(-2) / (n * n) as f64;
            }
        }
    }
    let count = cloud.len() as f64;
    assert!(
        (count / integral - 1.0).abs() < 0.1,
        "{count} nodes, ∫ h^-2 = {integral}"
    );
    let estimate = estimate_node_count(&domain, &spec).unwrap();
    assert!(
        (count / estimate - 1.0).abs() < 0.1,
        "{count} nodes, estimate {estimate}"
    );
}

#[test]
fn graded_clouds_are_inside_and_the_same_on_any_thread_count() {
    let domain = plate();
    let spec = graded(0.1, GRADING);
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| generate(&domain, &spec).unwrap())
    };
    let one = on(1);
    assert_eq!(one, on(2));
    assert_eq!(one, on(4));
    assert!(one.points.iter().all(|x| domain.distance(x) < 0.0));
    let spacings = one.node_spacing.as_ref().unwrap();
    let finest = spacings.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(finest, 0.0125);
    assert_eq!(one.spacing_of(0), spacings[0]);
}

#[test]
fn bad_gradings_are_refused() {
    let domain = plate();
    let negative = generate(&domain, &graded(0.1, "x - 0.5")).unwrap_err();
    assert!(matches!(negative, CloudError::InvalidGrading { value, .. } if value <= 0.0));
    assert!(negative.to_string().contains("grading"));
    assert!(matches!(
        generate(&domain, &graded(0.1, "1e-6")),
        Err(CloudError::GradingTooFine { .. })
    ));
    let jittered = CloudSpec {
        layout: Layout::Jittered {
            jitter: 0.1,
            seed: 1,
        },
        ..graded(0.1, "1")
    };
    assert!(matches!(
        jittered.validate(),
        Err(CloudError::GradingUnsupported(_))
    ));
    let fitted = CloudSpec {
        boundary: BoundaryMode::Fitted,
        ..graded(0.1, "1")
    };
    assert!(matches!(
        generate(&domain, &fitted),
        Err(CloudError::GradingUnsupported(_))
    ));
}
