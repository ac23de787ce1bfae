//! Zero-order and linear consistency of the classical gradients; parallel equals serial.

use super::*;

fn check_consistency<const D: usize>(setup: &Setup<D>, label: &str) {
    let n = setup.cloud.len();
    let points = &setup.cloud.points;
    let ones = vec![3.7; n];
    let slope = Point::<D>::from_fn(|k, _| 1.0 + k as f64);
    let linear: Vec<f64> = points.iter().map(|x| slope.dot(x) - 0.3).collect();
    for kind in GradientKind::CLASSICAL {
        let g = setup.gradient(kind);
        // Zero order: ∇c = 0 to round-off, and Σ_j A_ij = 0 (A_ii + Σ_j a_ij).
        let scale = g.coefficients.iter().map(|a| a.norm()).fold(0.0, f64::max);
        let constant = g.apply(&setup.neighbours, &ones);
        assert!(constant.iter().all(|c| c.norm() == 0.0), "{label} {kind}");
        for i in 0..n {
            let range = setup.neighbours.offsets()[i]..setup.neighbours.offsets()[i + 1];
            let row_sum =
                g.diagonal(&setup.neighbours, i) + g.coefficients[range].iter().sum::<Point<D>>();
            assert!(row_sum.norm() <= 1e-12 * scale, "{label} {kind} node {i}");
        }
        // Linear consistency.
        let errors = g.consistency_errors(&setup.neighbours, points);
        let worst = errors.iter().cloned().fold(0.0, f64::max);
        let gradient = g.apply(&setup.neighbours, &linear);
        let worst_linear = gradient
            .iter()
            .map(|d| (d - slope).norm() / slope.norm())
            .fold(0.0, f64::max);
        if kind.is_linearly_consistent() {
            assert!(worst <= 1e-10, "{label} {kind}: {worst:e}");
            assert!(worst_linear <= 1e-10, "{label} {kind}: {worst_linear:e}");
        } else {
            assert!(worst > 1e-3, "{label} {kind}: {worst:e}");
            assert!(worst_linear > 1e-3, "{label} {kind}: {worst_linear:e}");
        }
    }
}

#[test]
fn consistency_on_jittered_clouds_2d() {
    for seed in [1, 2, 3] {
        for boundary in [BoundaryMode::Embedded, BoundaryMode::Fitted] {
            for volumes in [Volumes::Lattice, Volumes::Shepard] {
                let s = Setup::<2>::unit_box(0.05, jittered(seed), boundary, volumes);
                check_consistency(&s, &format!("2D seed {seed} {boundary:?} {volumes:?}"));
            }
        }
    }
}

#[test]
fn consistency_on_jittered_clouds_3d() {
    for seed in [4, 5] {
        for boundary in [BoundaryMode::Embedded, BoundaryMode::Fitted] {
            let s = Setup::<3>::unit_box(0.125, jittered(seed), boundary, Volumes::Shepard);
            check_consistency(&s, &format!("3D seed {seed} {boundary:?}"));
        }
    }
}

#[test]
fn consistency_on_poisson_disk_cloud() {
    let s = Setup::<2>::unit_box(
        0.05,
        Layout::PoissonDisk { seed: 9 },
        BoundaryMode::Fitted,
        Volumes::Shepard,
    );
    check_consistency(&s, "2D Poisson disk");
}

#[test]
fn parallel_build_equals_serial_bit_for_bit() {
    let s = Setup::<2>::unit_box(0.04, jittered(7), BoundaryMode::Fitted, Volumes::Shepard);
    let (points, nb, k, v) = (&s.cloud.points, &s.neighbours, &s.kernels, &s.volumes);
    for kind in GradientKind::CLASSICAL {
        let parallel = build::build(kind, points, nb, k, v, true).unwrap();
        let serial = build::build(kind, points, nb, k, v, false).unwrap();
        assert_eq!(parallel, serial, "{kind}");
        assert_eq!(parallel, s.gradient(kind), "{kind}");
    }
}

#[test]
fn rsph1_and_mls_agree_with_their_definitions_on_one_node() {
    // A direct evaluation of the formulas of docs/theory.md §2 at one node, with the full
    // (D+1)×(D+1) MLS moment matrix.
    let s = Setup::<2>::unit_box(0.1, jittered(11), BoundaryMode::Fitted, Volumes::Shepard);
    let i = 40;
    let st = Stencil::new(i, &s.cloud.points, &s.neighbours, &s.kernels, &s.volumes);
    let rsph1 = s.gradient(GradientKind::Rsph1);
    let mls = s.gradient(GradientKind::Mls);
    let start = s.neighbours.offsets()[i];
    let mut b = nalgebra::Matrix2::zeros();
    let mut m = nalgebra::Matrix3::new(
        s.kernels.self_value[i],
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    );
    for (_, d, vj, w, dw) in st.pairs() {
        b += dw * vj * d.transpose();
        let p = nalgebra::Vector3::new(1.0, d[0], d[1]);
        m += p * p.transpose() * w;
    }
    let (b, m) = (b.try_inverse().unwrap(), m.try_inverse().unwrap());
    for (l, (_, d, vj, w, dw)) in st.pairs().enumerate() {
        let expected = b * dw * vj;
        assert!(
            (rsph1.coefficients[start + l] - expected).norm() <= 1e-12 * expected.norm().max(1.0)
        );
        let full = m * nalgebra::Vector3::new(1.0, d[0], d[1]) * w;
        let expected = Point::<2>::new(full[1], full[2]);
        let got = mls.coefficients[start + l];
        assert!(
            (got - expected).norm() <= 1e-10 * expected.norm().max(1.0),
            "{got} {expected}"
        );
    }
}

#[test]
fn names_round_trip() {
    for kind in GradientKind::ALL {
        assert_eq!(GradientKind::from_name(kind.name()), Some(kind));
        assert_eq!(kind.to_string(), kind.name());
    }
    assert_eq!(GradientKind::from_name("SPH"), None);
    assert_eq!(
        GradientKind::ALL.map(GradientKind::name),
        ["sph", "rsph0", "rsph1", "mls", "mls2", "volume"]
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// Zero-order consistency of every kind and linear consistency of RSPH1 and MLS on any
    /// jittered cloud of the unit square (up to ±30 %), fitted or embedded.
    #[test]
    fn consistency_holds_on_random_clouds(
        seed in 0u64..10_000,
        jitter in 0.0..0.3f64,
        fitted in proptest::prelude::any::<bool>(),
    ) {
        let boundary = if fitted { BoundaryMode::Fitted } else { BoundaryMode::Embedded };
        let s = Setup::<2>::unit_box(0.08, Layout::Jittered { jitter, seed }, boundary, Volumes::Shepard);
        let n = s.cloud.len();
        for kind in GradientKind::CLASSICAL {
            let g = s.gradient(kind);
            let constant = g.apply(&s.neighbours, &vec![1.0; n]);
            proptest::prop_assert!(constant.iter().all(|c| c.norm() == 0.0), "{kind}");
            if kind.is_linearly_consistent() {
                let worst = g
                    .max_consistency_error(&s.neighbours, &s.cloud.points);
                proptest::prop_assert!(worst <= 1e-10, "{kind}: {worst:e}");
            }
        }
    }
}
