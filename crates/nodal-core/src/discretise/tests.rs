//! [`discretise`] on a graded cloud: variable supports, per-node Voronoi reach and pair radii
//! still give a linearly consistent gradient that the exact correction makes compatible.

use super::*;
use crate::cloud::{generate, BoundaryMode, Layout};
use crate::expression::Expression;
use crate::geometry::{Ball, Crack, Cuboid, Difference, Sdf, Shape};
use crate::kernel::KernelKind;

/// `[0, 1]²` minus the disk of radius 0.2 at the origin, a lattice of step 0.1 graded to
/// 0.0125 on the hole.
fn graded_plate() -> (Difference<2>, CloudSpec, PointCloud<2>) {
    let domain = Difference::new(
        Box::new(Cuboid::new(Point::zeros(), Point::repeat(1.0)).unwrap()) as Shape<2>,
        Box::new(Ball::new(Point::zeros(), 0.2).unwrap()),
    )
    .unwrap();
    let grading = "min(1, 0.125 + 1.5*max(sqrt(x^2 + y^2) - 0.2, 0))";
    let spec = CloudSpec {
        grading: Some(Expression::parse(grading).unwrap()),
        ..CloudSpec::uniform(0.1, Layout::Lattice, BoundaryMode::Embedded)
    };
    let cloud = generate(&domain, &spec).unwrap();
    (domain, spec, cloud)
}

fn spec(boundary: BoundaryChoice) -> DiscretisationSpec {
    DiscretisationSpec {
        gradient: GradientKind::Mls,
        boundary,
        ..DiscretisationSpec::default()
    }
}

/// Linear consistency `Σ_j a_ij (x_j − x_i) = I` to 1e-10, `Σ V_i = |Ω|` to 1e-12 (relative),
/// the corrected `max_j |∇*1_j| ≤ 1e-8` (it starts above 1), for both boundary models.
#[test]
fn corrected_operators_of_a_graded_cloud_are_consistent_and_compatible() {
    let (domain, lattice, cloud) = graded_plate();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 3.0 * cloud.spacing).unwrap();
    for boundary in [BoundaryChoice::Points, BoundaryChoice::Nodes] {
        let d = discretise(&cloud, Some(&lattice), &kernel, &domain, &spec(boundary)).unwrap();
        let area = 1.0 - std::f64::consts::PI * 0.04 / 4.0;
        let total: f64 = d.volumes.iter().sum();
        assert!((total / area - 1.0).abs() < 1e-12, "Σ V = {total}");
        for i in 0..cloud.len() {
            let range = d.neighbours.offsets()[i]..d.neighbours.offsets()[i + 1];
            let moment = d.neighbours.neighbours(i).iter().zip(range).fold(
                nalgebra::Matrix2::zeros(),
                |m, (&j, p)| {
                    m + d.gradient.coefficients[p]
                        * (cloud.points[j as usize] - cloud.points[i]).transpose()
                },
            );
            let error = (moment - nalgebra::Matrix2::identity()).abs().max();
            assert!(error < 1e-10, "node {i}: {error:e}");
        }
        assert!(d.initial_compatibility.max > 1.0, "{boundary:?}");
        assert!(
            d.compatibility.max < 1e-8,
            "{boundary:?}: {:e}",
            d.compatibility.max
        );
    }
}

/// Partition-of-unity volumes with their own gradient, on an embedded disk and on a fitted
/// square: `Σ V_i` is the grid's measure, the volume gradient is exact on linear fields and
/// compatible to round-off with the volumes' boundary terms, without any correction; other
/// combinations of the volume gradient are refused or built as asked.
#[test]
fn partition_volumes_give_consistent_compatible_operators_without_correction() {
    let disk = Ball::new(Point::<2>::repeat(0.5), 0.4).unwrap();
    let square = Cuboid::new(Point::<2>::zeros(), Point::repeat(1.0)).unwrap();
    let jitter = Layout::Jittered {
        jitter: 0.25,
        seed: 2,
    };
    let grid = IntegrationGrid {
        cells_per_spacing: 2,
        order: 2,
    };
    let spec = DiscretisationSpec {
        gradient: GradientKind::Volume,
        volumes: VolumeChoice::Integrated(grid),
        correction: CorrectionChoice::None,
        ..spec(BoundaryChoice::Points)
    };
    for (domain, boundary) in [
        (&disk as &dyn Sdf<2>, BoundaryMode::Embedded),
        (&square, BoundaryMode::Fitted),
    ] {
        let lattice = CloudSpec::uniform(0.1, jitter, boundary);
        let cloud = generate(domain, &lattice).unwrap();
        let kernel = Kernel::<2>::new(KernelKind::WendlandC4, 2.6 * cloud.spacing).unwrap();
        let d = discretise(&cloud, Some(&lattice), &kernel, domain, &spec).unwrap();
        let consistency = d.gradient.consistency_errors(&d.neighbours, &cloud.points);
        let worst = consistency.iter().copied().fold(0.0, f64::max);
        assert!(worst < 1e-10, "{boundary:?}: consistency {worst:e}");
        assert!(
            d.compatibility.max < 1e-12,
            "{boundary:?}: {:e}",
            d.compatibility.max
        );
        let total: f64 = d.volumes.iter().sum();
        let classical = DiscretisationSpec {
            gradient: GradientKind::Sph,
            ..spec.clone()
        };
        let sph = discretise(&cloud, Some(&lattice), &kernel, domain, &classical).unwrap();
        assert_eq!(sph.volumes, d.volumes);
        assert!(
            sph.compatibility.max > 1.0,
            "SPH on PU volumes is not compatible"
        );
        if boundary == BoundaryMode::Fitted {
            assert!((total - 1.0).abs() < 1e-13, "Σ V = {total}");
        }
    }
    let corrected = DiscretisationSpec {
        correction: CorrectionChoice::Exact,
        ..spec
    };
    let cloud = generate(
        &square,
        &CloudSpec::uniform(0.2, jitter, BoundaryMode::Fitted),
    )
    .unwrap();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC4, 2.6 * cloud.spacing).unwrap();
    assert!(matches!(
        discretise(&cloud, None, &kernel, &square, &corrected),
        Err(DiscretiseError::Conflict(
            SpecConflict::CorrectedVolumeGradient
        ))
    ));
}

/// The volume gradient of Voronoi volumes is compatible with the cells' boundary terms (it is
/// not linearly consistent); in 3D it is refused with a clear error.
#[test]
fn voronoi_volume_gradient_is_compatible_in_2d_and_refused_in_3d() {
    let square = Cuboid::new(Point::<2>::zeros(), Point::repeat(1.0)).unwrap();
    let jitter = Layout::Jittered {
        jitter: 0.25,
        seed: 4,
    };
    let volume = DiscretisationSpec {
        gradient: GradientKind::Volume,
        correction: CorrectionChoice::None,
        ..spec(BoundaryChoice::Nodes)
    };
    let cloud = generate(
        &square,
        &CloudSpec::uniform(0.1, jitter, BoundaryMode::Fitted),
    )
    .unwrap();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * cloud.spacing).unwrap();
    let d = discretise(&cloud, None, &kernel, &square, &volume).unwrap();
    assert!(d.compatibility.max < 1e-10, "{:e}", d.compatibility.max);
    let cube = Cuboid::new(Point::<3>::zeros(), Point::repeat(1.0)).unwrap();
    let cloud = generate(
        &cube,
        &CloudSpec::uniform(0.25, jitter, BoundaryMode::Fitted),
    )
    .unwrap();
    let kernel = Kernel::<3>::new(KernelKind::WendlandC2, 2.6 * cloud.spacing).unwrap();
    let error = discretise(&cloud, None, &kernel, &cube, &volume).unwrap_err();
    assert!(
        error.to_string().contains("not available for 3D"),
        "{error}"
    );
}

/// A crack cuts the partition-of-unity shape functions (visibility per point): the volumes
/// still sum to the grid's measure, the volume gradient stays exact on linear fields and
/// compatible, and two nodes facing each other across the crack are all but decoupled.
#[test]
fn partition_volumes_follow_the_visibility_of_a_crack() {
    let square = Cuboid::new(Point::<2>::zeros(), Point::repeat(1.0)).unwrap();
    let crack = Crack::new(Point::from([0.3, 0.51]), Point::from([0.7, 0.51]));
    let lattice = CloudSpec::uniform(0.1, Layout::Lattice, BoundaryMode::Fitted);
    let cloud = generate(&square, &lattice).unwrap();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC4, 2.6 * cloud.spacing).unwrap();
    let spec = DiscretisationSpec {
        gradient: GradientKind::Volume,
        volumes: VolumeChoice::Integrated(IntegrationGrid {
            cells_per_spacing: 2,
            order: 2,
        }),
        correction: CorrectionChoice::None,
        cracks: vec![crack],
        ..spec(BoundaryChoice::Nodes)
    };
    let d = discretise(&cloud, None, &kernel, &square, &spec).unwrap();
    let total: f64 = d.volumes.iter().sum();
    assert!((total - 1.0).abs() < 1e-13, "Σ V = {total}");
    let consistency = d.gradient.consistency_errors(&d.neighbours, &cloud.points);
    assert!(consistency.iter().all(|e| *e < 1e-10));
    assert!(d.compatibility.max < 1e-12, "{:e}", d.compatibility.max);
    // The nodes nearest to points just below and above the middle of the crack: their
    // supports overlap across it and, barely, around the tips (0.21 away for H = 0.26), so
    // their coupling all but vanishes (measured 1.4e-14).
    let nearest = |y: Point<2>| {
        (0..cloud.len())
            .min_by(|&a, &b| {
                (cloud.points[a] - y)
                    .norm()
                    .total_cmp(&(cloud.points[b] - y).norm())
            })
            .unwrap()
    };
    let (below, above) = (
        nearest(Point::from([0.5, 0.46])),
        nearest(Point::from([0.5, 0.56])),
    );
    assert!(crack.crosses(&cloud.points[below], &cloud.points[above]));
    let p = d
        .neighbours
        .neighbours(below)
        .binary_search(&(above as u32))
        .unwrap();
    let row = &d.gradient.coefficients[d.neighbours.offsets()[below]..];
    let largest = row[..d.neighbours.neighbours(below).len()]
        .iter()
        .map(|a| a.norm())
        .fold(0.0, f64::max);
    assert!(
        row[p].norm() < 1e-10 * largest,
        "{:e} of {largest:e}",
        row[p].norm()
    );
}

/// Two disks of radius 0.38, 0.2 apart (no stencil between them), in a ±25 % jittered lattice
/// of step 0.05: a cloud of two bodies.
fn two_disks() -> (crate::geometry::Union<2>, CloudSpec, PointCloud<2>) {
    let domain = crate::geometry::Union::new(vec![
        Box::new(Ball::new(Point::from([-0.48, 0.0]), 0.38).unwrap()) as Shape<2>,
        Box::new(Ball::new(Point::from([0.48, 0.0]), 0.38).unwrap()),
    ])
    .unwrap();
    let jitter = Layout::Jittered {
        jitter: 0.25,
        seed: 7,
    };
    let lattice = CloudSpec::uniform(0.05, jitter, BoundaryMode::Embedded);
    let cloud = generate(&domain, &lattice).unwrap();
    (domain, lattice, cloud)
}

/// On two bodies, every correction (exact and approximate, boundary points with matrix volumes
/// and terms at nodes) makes each body compatible: the precondition is fixed body by body (gap
/// ≤ 1e-12 on the worst body), the exact correction brings each body's `max_j |∇̃*1_j|` to
/// 1e-10 of its uncorrected value, the approximate one reaches its target (measured on every
/// node after forming `∇̃`), and the
/// gradient stays linearly consistent.
#[test]
fn every_correction_handles_a_cloud_of_two_bodies() {
    let (domain, lattice, cloud) = two_disks();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 3.0 * cloud.spacing).unwrap();
    let run = |boundary, correction| {
        let spec = DiscretisationSpec {
            correction,
            ..spec(boundary)
        };
        discretise(&cloud, Some(&lattice), &kernel, &domain, &spec).unwrap()
    };
    for boundary in [BoundaryChoice::Points, BoundaryChoice::Nodes] {
        let before = run(boundary, CorrectionChoice::None);
        assert_eq!(before.bodies.count, 2);
        let members = before.bodies.members();
        let body_max = |d: &Discretisation<2>, nodes: &[usize]| {
            let c: Vec<Point<2>> = nodes.iter().map(|&j| d.compatibility_vectors[j]).collect();
            let v: Vec<f64> = nodes.iter().map(|&j| d.volumes[j]).collect();
            compatibility(&c, &v).max
        };
        let exact = run(boundary, CorrectionChoice::Exact);
        assert!(
            exact.boundary.gaps().1 <= 1e-12,
            "{boundary:?}: {:?}",
            exact.boundary.gaps()
        );
        for nodes in &members {
            let (was, is) = (body_max(&before, nodes), body_max(&exact, nodes));
            assert!(
                was > 1.0 && is <= 1e-10 * was,
                "{boundary:?}: {is:e} (before {was:e})"
            );
        }
        let target = 1e-3 * before.initial_compatibility.l2;
        let approximate = run(
            boundary,
            CorrectionChoice::Approximate { tolerance: target },
        );
        assert_eq!(
            approximate.correction.as_ref().unwrap().converged,
            Some(true)
        );
        let l2 = approximate.compatibility.l2;
        assert!(l2 <= target, "{boundary:?}: {l2:e} for {target:e}");
        for d in [&exact, &approximate] {
            let consistency = d
                .gradient
                .max_consistency_error(&d.neighbours, &cloud.points);
            assert!(consistency <= 1e-10, "{boundary:?}: {consistency:e}");
        }
    }
}
