//! The exact correction: compatibility to round-off, linear consistency and sparsity kept.

use super::*;

/// Volumes of the fitted lattice box: `h^D / 2^m` for a node on `m` faces (the clipped Voronoi
/// cells of the vertex lattice; jitter of interior nodes changes the true cells but not the sum,
/// which is all the geometric precondition needs).
pub(super) fn box_volumes<const D: usize>(setup: &Setup<D>) -> Vec<f64> {
    let h = setup.cloud.spacing;
    setup
        .box_boundary_weights()
        .iter()
        .map(|g| {
            let faces = g.iter().filter(|c| **c != 0.0).count() as i32;
            h.powi(D as i32) * 0.5_f64.powi(faces)
        })
        .collect()
}

fn check_correction<const D: usize>(h: f64, seed: u64, kind: GradientKind) {
    let mut setup = Setup::<D>::unit_box(h, jittered(seed), BoundaryMode::Fitted, Volumes::Lattice);
    setup.volumes = box_volumes(&setup);
    let gamma = setup.box_boundary_weights();
    // The geometric precondition holds exactly for these weights.
    let total: f64 = setup.volumes.iter().sum();
    assert!((total - 1.0).abs() < 1e-12);
    let sum_gamma: Point<D> = gamma.iter().sum();
    assert!(sum_gamma.norm() < 1e-12);
    let base = setup.gradient(kind);
    let reverse = reverse_pairs(&setup.neighbours);
    let c = compatibility_vectors(&base, &setup.neighbours, &reverse, &setup.volumes, &gamma);
    let before = compatibility(&c, &setup.volumes);
    let corrected = correct_exact(
        &setup.cloud.points,
        &setup.neighbours,
        &setup.kernels.value,
        &setup.volumes,
        &base,
        &c,
    )
    .unwrap();
    let g = &corrected.gradient;

    assert_eq!(
        g.coefficients.len(),
        base.coefficients.len(),
        "sparsity pattern kept"
    );
    let c_after = compatibility_vectors(g, &setup.neighbours, &reverse, &setup.volumes, &gamma);
    let after = compatibility(&c_after, &setup.volumes);
    assert!(
        after.max <= 1e-10 * before.max,
        "{kind}: max |∇̃*1| {:.3e} (before {:.3e})",
        after.max,
        before.max
    );
    let consistency = g
        .consistency_errors(&setup.neighbours, &setup.cloud.points)
        .into_iter()
        .fold(0.0, f64::max);
    assert!(
        consistency <= 1e-10,
        "{kind}: consistency error {consistency:.3e}"
    );
    let ones = vec![1.0; setup.cloud.len()];
    let zero_order = g
        .apply(&setup.neighbours, &ones)
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    assert_eq!(zero_order, 0.0);
}

#[test]
fn exact_correction_makes_rsph1_and_mls_compatible_in_2d() {
    for seed in [1, 2] {
        check_correction::<2>(0.05, seed, GradientKind::Rsph1);
        check_correction::<2>(0.05, seed, GradientKind::Mls);
    }
}

#[test]
fn exact_correction_makes_rsph1_and_mls_compatible_in_3d() {
    check_correction::<3>(0.2, 3, GradientKind::Rsph1);
    check_correction::<3>(0.2, 4, GradientKind::Mls);
}

#[test]
fn correction_rejects_a_gradient_that_is_not_linearly_consistent() {
    let setup = Setup::<2>::unit_box(0.1, jittered(1), BoundaryMode::Fitted, Volumes::Lattice);
    let base = setup.gradient(GradientKind::Sph);
    let c = vec![Point::<2>::zeros(); setup.cloud.len()];
    let e = correct_exact(
        &setup.cloud.points,
        &setup.neighbours,
        &setup.kernels.value,
        &setup.volumes,
        &base,
        &c,
    );
    assert!(
        matches!(e, Err(CorrectionError::NotLinearlyConsistent { .. })),
        "{e:?}"
    );
}
