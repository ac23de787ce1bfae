//! The uniform-pressure flow on small clouds: it lowers the defect (the sign is right: the
//! first full step is accepted), keeps interior nodes inside beyond the margin, boundary nodes
//! on ∂Ω and corners in place, and gives the same cloud on one thread and on several.

use super::*;
use crate::cloud::{generate, BoundaryMode, Layout, NodeKind};
use crate::discretise::VolumeChoice;
use crate::geometry::{Ball, Cuboid};
use crate::kernel::KernelKind;
use crate::operator::GradientKind;
use crate::Point;

fn operators(gradient: GradientKind) -> DiscretisationSpec {
    DiscretisationSpec {
        gradient,
        volumes: VolumeChoice::Shepard,
        ..DiscretisationSpec::default()
    }
}

fn jittered(h: f64, boundary: BoundaryMode) -> CloudSpec {
    CloudSpec::uniform(
        h,
        Layout::Jittered {
            jitter: 0.3,
            seed: 7,
        },
        boundary,
    )
}

fn kernel(h: f64) -> Kernel<2> {
    Kernel::new(KernelKind::WendlandC2, 2.6 * h).unwrap()
}

/// [`adapt`] of `cloud`, generated on `lattice` over `domain`, with the kernel of the lattice
/// spacing.
fn adapted(
    domain: &dyn Sdf<2>,
    lattice: &CloudSpec,
    cloud: &PointCloud<2>,
    spec: &DiscretisationSpec,
    parameters: &AdaptSpec,
    report: impl FnMut(&AdaptRecord),
) -> Result<Adapted<2>, AdaptError> {
    let kernel = kernel(lattice.spacing);
    adapt(
        cloud,
        Some(lattice),
        &kernel,
        domain,
        spec,
        parameters,
        report,
    )
}

fn unit_square() -> Cuboid<2> {
    Cuboid::new(Point::zeros(), Point::repeat(1.0)).unwrap()
}

/// Fitted ±30 % jittered unit square, SPH with Shepard volumes, 40 iterations at h = 0.1: the
/// defect decreases monotonically and by more than 1.8× (3.43 → 1.74; at this spacing most of
/// what remains is the boundary layer that an exact lattice has too), the first step needs no backtracking,
/// interior nodes end at `φ ≤ −h/4`, boundary nodes on ∂Ω and the four corners where they were.
#[test]
fn flow_lowers_the_defect_and_keeps_the_fitted_square() {
    let h = 0.1;
    let domain = unit_square();
    let lattice = jittered(h, BoundaryMode::Fitted);
    let cloud = generate(&domain, &lattice).unwrap();
    let parameters = AdaptSpec {
        iterations: 40,
        ..AdaptSpec::default()
    };
    let mut seen = 0;
    let spec = operators(GradientKind::Sph);
    let a = adapted(&domain, &lattice, &cloud, &spec, &parameters, |_| seen += 1).unwrap();
    assert_eq!(seen, a.history.len());
    let l2: Vec<f64> = a.history.iter().map(|r| r.compatibility.l2).collect();
    assert!(l2.windows(2).all(|w| w[1] <= w[0]), "{l2:?}");
    assert!(l2[l2.len() - 1] < 0.55 * l2[0], "{l2:?}");
    assert_eq!(
        a.history[1].step, parameters.step,
        "the first step went uphill"
    );
    assert!(a
        .history
        .iter()
        .all(|r| r.largest_move <= parameters.max_move * (1.0 + 1e-12)));
    assert_eq!(a.discretisation.correction, None);
    let corners = domain.feature_points();
    for (i, (x, x0)) in a.cloud.points.iter().zip(&cloud.points).enumerate() {
        let phi = domain.distance(x);
        match cloud.kinds[i] {
            NodeKind::Interior => assert!(phi <= -0.25 * h, "node {i} at {x:?}: φ = {phi}"),
            NodeKind::Boundary => {
                assert!(phi <= 0.0 && phi.abs() <= 1e-10 * h, "node {i}: φ = {phi}");
                if corners.iter().any(|c| (c - x0).norm() < 1e-12) {
                    assert_eq!(x, x0, "corner {i} moved");
                }
            }
        }
    }
    let moved = (0..cloud.len())
        .filter(|&i| cloud.kinds[i] == NodeKind::Boundary && a.cloud.points[i] != cloud.points[i])
        .count();
    assert!(moved > 0, "no boundary node slid");
}

/// Embedded ±30 % jittered disk with boundary points, RSPH1: the defect falls and every node
/// stays inside, no nearer to the circle than a quarter of `h` or than it started.
#[test]
fn embedded_nodes_stay_inside_the_disk() {
    let h = 0.1;
    let domain = Ball::new(Point::<2>::zeros(), 0.5).unwrap();
    let lattice = jittered(h, BoundaryMode::Embedded);
    let cloud = generate(&domain, &lattice).unwrap();
    let parameters = AdaptSpec {
        iterations: 15,
        ..AdaptSpec::default()
    };
    let spec = operators(GradientKind::Rsph1);
    let a = adapted(&domain, &lattice, &cloud, &spec, &parameters, |_| {}).unwrap();
    let first = a.history[0].compatibility.l2;
    assert!(a.discretisation.compatibility.l2 < first, "{:?}", a.history);
    for (x, x0) in a.cloud.points.iter().zip(&cloud.points) {
        let limit = (-0.25 * h).max(domain.distance(x0));
        assert!(domain.distance(x) <= limit, "{x:?} from {x0:?}");
    }
}

/// Box corners are fixed and the nodes of its faces slide; nothing on a circle is sharp.
#[test]
fn corners_are_fixed_and_faces_slide() {
    let h = 0.1;
    let square = unit_square();
    let cloud = generate(&square, &jittered(h, BoundaryMode::Fitted)).unwrap();
    let m = motions(&cloud, &square);
    for (i, x) in cloud.points.iter().enumerate() {
        let corner = square
            .feature_points()
            .iter()
            .any(|c| (c - x).norm() < 1e-12);
        let expected = match (cloud.kinds[i], corner) {
            (NodeKind::Interior, _) => Motion::Free,
            (NodeKind::Boundary, true) => Motion::Fixed,
            (NodeKind::Boundary, false) => Motion::Slide,
        };
        assert_eq!(m[i], expected, "node {i} at {x:?}");
    }
    let disk = Ball::new(Point::<2>::zeros(), 0.5).unwrap();
    let cloud = generate(&disk, &jittered(h, BoundaryMode::Fitted)).unwrap();
    assert!(motions(&cloud, &disk).iter().all(|m| *m != Motion::Fixed));
}

/// The same adapted cloud, bit for bit, on one thread and on four.
#[test]
fn parallel_equals_serial() {
    let h = 0.1;
    let domain = unit_square();
    let lattice = jittered(h, BoundaryMode::Fitted);
    let cloud = generate(&domain, &lattice).unwrap();
    let parameters = AdaptSpec {
        iterations: 5,
        ..AdaptSpec::default()
    };
    let spec = operators(GradientKind::Sph);
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| adapted(&domain, &lattice, &cloud, &spec, &parameters, |_| {}).unwrap())
    };
    let (one, four) = (run(1), run(4));
    assert_eq!(one.cloud.points, four.cloud.points);
    assert_eq!(one.history, four.history);
}

/// A target already met stops at once; each parameter out of range is named.
#[test]
fn target_and_parameter_checks() {
    let h = 0.1;
    let domain = unit_square();
    let lattice = jittered(h, BoundaryMode::Fitted);
    let cloud = generate(&domain, &lattice).unwrap();
    let spec = operators(GradientKind::Sph);
    let parameters = AdaptSpec {
        target: Some(1e9),
        ..AdaptSpec::default()
    };
    let a = adapted(&domain, &lattice, &cloud, &spec, &parameters, |_| {}).unwrap();
    assert_eq!(
        (a.iterations(), a.trials, a.stop),
        (0, 0, StopReason::Target)
    );
    assert_eq!(a.cloud, cloud);
    let base = AdaptSpec::default();
    for (bad, name) in [
        (AdaptSpec { step: 0.0, ..base }, "step"),
        (
            AdaptSpec {
                iterations: 0,
                ..base
            },
            "iterations",
        ),
        (
            AdaptSpec {
                target: Some(-1.0),
                ..base
            },
            "target",
        ),
        (
            AdaptSpec {
                max_move: 0.6,
                ..base
            },
            "max_move",
        ),
        (
            AdaptSpec {
                margin: 0.5,
                ..base
            },
            "margin",
        ),
    ] {
        match bad.validate() {
            Err(AdaptError::InvalidParameter { parameter, .. }) => assert_eq!(parameter, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// Measurement, not a check: the defect history of the fitted and the embedded square, SPH
/// (and RSPH1) with Shepard volumes, and where the residual sits (corners, sliding boundary
/// nodes, the interior layer within `1.5 h` of ∂Ω, the rest) and its largest node. `cargo test --release -p nodal-core adapt -- --ignored --nocapture`.
#[test]
#[ignore = "measurement; run in release"]
fn defect_history_and_where_it_remains() {
    let domain = unit_square();
    let (sph, rsph1) = (GradientKind::Sph, GradientKind::Rsph1);
    let runs = [
        (sph, BoundaryMode::Fitted, 0.0, 0.05),
        (sph, BoundaryMode::Fitted, 0.25, 0.05),
        (sph, BoundaryMode::Fitted, 0.25, 0.025),
        (sph, BoundaryMode::Fitted, 0.25, 0.0125),
        (sph, BoundaryMode::Fitted, 0.25, 0.01),
        (sph, BoundaryMode::Embedded, 0.25, 0.05),
        (sph, BoundaryMode::Embedded, 0.25, 0.025),
        (rsph1, BoundaryMode::Fitted, 0.25, 0.05),
        (rsph1, BoundaryMode::Fitted, 0.25, 0.0125),
    ];
    for (gradient, boundary, jitter, h) in runs {
        {
            let layout = Layout::Jittered { jitter, seed: 1 };
            let lattice = CloudSpec::uniform(h, layout, boundary);
            let cloud = generate(&domain, &lattice).unwrap();
            let parameters = AdaptSpec {
                iterations: 200,
                ..AdaptSpec::default()
            };
            let spec = operators(gradient);
            let a = adapted(&domain, &lattice, &cloud, &spec, &parameters, |_| {}).unwrap();
            let l2: Vec<String> = a
                .history
                .iter()
                .step_by(25)
                .map(|r| format!("{:.3}", r.compatibility.l2))
                .collect();
            let d = &a.discretisation;
            let motion = motions(&a.cloud, &domain);
            let mut parts = [0.0; 4];
            let mut largest = (0.0, 0);
            for (j, x) in a.cloud.points.iter().enumerate() {
                let depth = -domain.distance(x);
                let part = match motion[j] {
                    Motion::Fixed => 0,
                    Motion::Slide => 1,
                    Motion::Free if depth < 1.5 * h => 2,
                    Motion::Free => 3,
                };
                let c = d.compatibility_vectors[j];
                parts[part] += c.norm_squared() / d.volumes[j];
                if c.norm() / d.volumes[j] > largest.0 {
                    largest = (c.norm() / d.volumes[j], j);
                }
            }
            let total: f64 = parts.iter().sum();
            let share: Vec<String> = parts.iter().map(|p| format!("{:.2}", p / total)).collect();
            println!(
                "{gradient:?} {boundary:?} jitter {jitter} h = {h}: {} iterations, {} trials, {:?}; l2 every 25: {}; final {:.3}; share of l2² at corners, sliding boundary nodes, depth < 1.5h, the rest: {}; max {:.1} at {:?} ({:?})",
                a.iterations(),
                a.trials,
                a.stop,
                l2.join(" "),
                d.compatibility.l2,
                share.join(" "),
                largest.0,
                a.cloud.points[largest.1].as_slice(),
                motion[largest.1],
            );
        }
    }
}
