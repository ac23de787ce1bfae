//! Errors of [`build_gradient`].

use super::*;

#[test]
fn collinear_stencils_are_singular_for_the_consistent_gradients_only() {
    // Five nodes on a line in 2D (and one far from them, so that the cloud spans the plane):
    // every moment matrix of the line is rank one.
    let points: Vec<Point<2>> = (0..5)
        .map(|k| Point::<2>::new(0.1 * k as f64, 0.0))
        .chain([Point::<2>::new(0.2, 10.0)])
        .collect();
    let cloud = PointCloud::from_points(points, None, 0.1).unwrap();
    let s = Setup::from_cloud(cloud, Volumes::Lattice);
    for kind in GradientKind::CLASSICAL {
        let result = build_gradient(kind, &s.cloud.points, &s.neighbours, &s.kernels, &s.volumes);
        if kind.is_linearly_consistent() {
            match result {
                Err(
                    OperatorError::SingularMoment { node, condition }
                    | OperatorError::SingularQuadraticFit {
                        node, condition, ..
                    },
                ) => {
                    assert_eq!(node, 0, "{kind}: the lowest failing node is reported");
                    assert!(condition > MAX_MOMENT_CONDITION, "{kind}: {condition}");
                }
                other => panic!("{kind}: {other:?}"),
            }
        } else {
            assert!(result.is_ok(), "{kind}");
        }
    }
}

#[test]
fn a_strip_two_particles_thick_carries_no_quadratic_fit() {
    // Two rows: RSPH1 and MLS fit a plane, MLS2 cannot fit the curvature across the strip.
    let points: Vec<Point<2>> = (0..20)
        .map(|k| Point::<2>::new(0.1 * (k / 2) as f64, 0.1 * (k % 2) as f64))
        .collect();
    let cloud = PointCloud::from_points(points, None, 0.1).unwrap();
    let s = Setup::from_cloud(cloud, Volumes::Lattice);
    let build = |kind| build_gradient(kind, &s.cloud.points, &s.neighbours, &s.kernels, &s.volumes);
    assert!(build(GradientKind::Rsph1).is_ok());
    assert!(build(GradientKind::Mls).is_ok());
    let e = build(GradientKind::Mls2).unwrap_err();
    assert!(
        matches!(e, OperatorError::SingularQuadraticFit { needed: 5, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("three particles across"), "{e}");
}

#[test]
fn nearly_collinear_stencil_is_rejected_by_the_condition_threshold() {
    let points: Vec<Point<2>> = (0..5)
        .map(|k| Point::<2>::new(0.1 * k as f64, 1e-7 * (k * k) as f64))
        .collect();
    let cloud = PointCloud::from_points(points, None, 0.1).unwrap();
    let s = Setup::from_cloud(cloud, Volumes::Lattice);
    let result = build_gradient(
        GradientKind::Mls,
        &s.cloud.points,
        &s.neighbours,
        &s.kernels,
        &s.volumes,
    );
    let condition = match result {
        Err(OperatorError::SingularMoment { condition, .. }) => condition,
        other => panic!("{other:?}"),
    };
    assert!(
        condition.is_finite() && condition > MAX_MOMENT_CONDITION,
        "{condition}"
    );
}

#[test]
fn bad_inputs_are_reported() {
    let s = Setup::<2>::unit_box(
        0.2,
        Layout::Lattice,
        BoundaryMode::Embedded,
        Volumes::Lattice,
    );
    let (points, nb, k) = (&s.cloud.points, &s.neighbours, &s.kernels);
    let short = &s.volumes[1..];
    assert_eq!(
        build_gradient(GradientKind::Sph, points, nb, k, short),
        Err(OperatorError::LengthMismatch {
            what: "volumes",
            expected: points.len(),
            found: points.len() - 1,
        })
    );
    let mut volumes = s.volumes.clone();
    volumes[3] = -1.0;
    assert_eq!(
        build_gradient(GradientKind::Rsph0, points, nb, k, &volumes),
        Err(OperatorError::InvalidVolume {
            node: 3,
            volume: -1.0
        })
    );
    volumes[3] = f64::NAN;
    assert!(matches!(
        build_gradient(GradientKind::Mls, points, nb, k, &volumes),
        Err(OperatorError::InvalidVolume { node: 3, .. })
    ));
}

/// `κ_F` of the RSPH1 and MLS moment matrices of `s`, worst over the nodes.
fn worst_conditions<const D: usize>(s: &Setup<D>) -> (f64, f64) {
    let condition = |m: nalgebra::SMatrix<f64, D, D>| m.norm() * m.try_inverse().unwrap().norm();
    (0..s.cloud.len()).fold((0.0_f64, 0.0_f64), |(rsph1, mls), i| {
        let st = Stencil::new(i, &s.cloud.points, &s.neighbours, &s.kernels, &s.volumes);
        let b = st
            .pairs()
            .fold(nalgebra::SMatrix::<f64, D, D>::zeros(), |m, p| {
                m + (p.4 * p.2) * p.1.transpose()
            });
        let (m0, m1) = st
            .pairs()
            .fold((st.self_value, Point::<D>::zeros()), |(m0, m1), p| {
                (m0 + p.3, m1 + p.1 * p.3)
            });
        let centroid = m1 / m0;
        let schur = st
            .pairs()
            .fold(centroid * centroid.transpose() * st.self_value, |m, p| {
                m + (p.1 - centroid) * (p.1 - centroid).transpose() * p.3
            });
        (rsph1.max(condition(b)), mls.max(condition(schur)))
    })
}

#[test]
fn moment_matrices_of_healthy_clouds_are_far_from_the_threshold() {
    let mut worst = (0.0_f64, 0.0_f64);
    for seed in [1, 2, 3] {
        for boundary in [BoundaryMode::Embedded, BoundaryMode::Fitted] {
            let s2 = Setup::<2>::unit_box(0.05, jittered(seed), boundary, Volumes::Shepard);
            let s3 = Setup::<3>::unit_box(0.125, jittered(seed), boundary, Volumes::Shepard);
            for (a, b) in [worst_conditions(&s2), worst_conditions(&s3)] {
                worst = (worst.0.max(a), worst.1.max(b));
            }
        }
    }
    println!("worst κ_F: RSPH1 {:.1}, MLS {:.1}", worst.0, worst.1);
    assert!(worst.0 < 1e2 && worst.1 < 1e2, "{worst:?}");
}
