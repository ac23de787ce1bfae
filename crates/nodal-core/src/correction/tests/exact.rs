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

/// The defect of `kind` on `setup` with boundary weights `gamma`, and its exact correction:
/// `(reverse pairs, C, corrected)`, the sparsity pattern checked.
fn correct_on<const D: usize>(
    setup: &Setup<D>,
    gamma: &[Point<D>],
    kind: GradientKind,
) -> (Vec<usize>, Vec<Point<D>>, Correction<D>) {
    let base = setup.gradient(kind);
    let reverse = reverse_pairs(&setup.neighbours);
    let c = compatibility_vectors(&base, &setup.neighbours, &reverse, &setup.volumes, gamma);
    let corrected = correct_exact(&fitted(setup, &base, &c), None).unwrap();
    assert_eq!(
        corrected.gradient.coefficients.len(),
        base.coefficients.len(),
        "sparsity pattern kept"
    );
    (reverse, c, corrected)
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
    let (reverse, c, corrected) = correct_on(&setup, &gamma, kind);
    let before = compatibility(&c, &setup.volumes);
    let g = &corrected.gradient;
    let c_after = compatibility_vectors(g, &setup.neighbours, &reverse, &setup.volumes, &gamma);
    let after = compatibility(&c_after, &setup.volumes);
    assert!(
        after.max <= 1e-10 * before.max,
        "{kind}: max |∇̃*1| {:.3e} (before {:.3e})",
        after.max,
        before.max
    );
    let consistency = g.max_consistency_error(&setup.neighbours, &setup.cloud.points);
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
    let e = correct_exact(&fitted(&setup, &base, &c), None);
    assert!(
        matches!(e, Err(CorrectionError::NotLinearlyConsistent { .. })),
        "{e:?}"
    );
}

/// Two jittered fitted unit boxes, the second shifted by 2 along `x` (a gap of 1, beyond `H`: no
/// pair between them), with the box volumes and boundary weights of each, so that the geometric
/// precondition holds on each body: the cloud (body 0 first), `Γ_j`, and the node count of
/// body 0.
fn two_boxes<const D: usize>(h: f64, seeds: [u64; 2]) -> (Setup<D>, Vec<Point<D>>, usize) {
    let boxes = seeds.map(|seed| {
        let mut s = Setup::<D>::unit_box(h, jittered(seed), BoundaryMode::Fitted, Volumes::Lattice);
        s.volumes = box_volumes(&s);
        s
    });
    let first = boxes[0].cloud.len();
    let mut cloud = boxes[0].cloud.clone();
    let mut shift = Point::<D>::zeros();
    shift[0] = 2.0;
    cloud
        .points
        .extend(boxes[1].cloud.points.iter().map(|x| x + shift));
    cloud.kinds.extend_from_slice(&boxes[1].cloud.kinds);
    let gamma = [
        boxes[0].box_boundary_weights(),
        boxes[1].box_boundary_weights(),
    ]
    .concat();
    let volumes = [boxes[0].volumes.clone(), boxes[1].volumes.clone()].concat();
    let mut setup = Setup::from_cloud(cloud, Volumes::Lattice);
    setup.volumes = volumes;
    (setup, gamma, first)
}

/// `max_j |C_j / V_j|` over the nodes `range`.
fn body_max<const D: usize>(c: &[Point<D>], volumes: &[f64], range: std::ops::Range<usize>) -> f64 {
    compatibility(&c[range.clone()], &volumes[range]).max
}

/// On a cloud of two bodies, `S` is singular with `D + 1` pins in all: the correction pins
/// `D + 1` nodes per body, and then each body is compatible to 1e-10 of its own uncorrected
/// defect, linearly consistent to 1e-10, with the pattern kept, and its corrected coefficients
/// are those the body gets alone (to 1e-9 of the largest).
fn check_two_bodies<const D: usize>(h: f64, kind: GradientKind) {
    let (setup, gamma, first) = two_boxes::<D>(h, [5, 6]);
    let n = setup.cloud.len();
    assert_eq!(crate::neighbours::Bodies::new(&setup.neighbours).count, 2);
    let (reverse, c, corrected) = correct_on(&setup, &gamma, kind);
    let g = &corrected.gradient;
    let pinned = corrected.multipliers.iter().filter(|m| m[0] == 0.0).count();
    assert_eq!(pinned, 2 * (D + 1), "D + 1 pinned nodes per body");
    let c_after = compatibility_vectors(g, &setup.neighbours, &reverse, &setup.volumes, &gamma);
    for range in [0..first, first..n] {
        let before = body_max(&c, &setup.volumes, range.clone());
        let after = body_max(&c_after, &setup.volumes, range.clone());
        assert!(
            after <= 1e-10 * before,
            "{kind}, nodes {range:?}: max |∇̃*1| {after:.3e} (before {before:.3e})"
        );
    }
    let consistency = g.max_consistency_error(&setup.neighbours, &setup.cloud.points);
    assert!(
        consistency <= 1e-10,
        "{kind}: consistency error {consistency:.3e}"
    );
    // Body 1 alone, corrected on its own: the same coefficients.
    let mut alone = Setup::<D>::unit_box(h, jittered(6), BoundaryMode::Fitted, Volumes::Lattice);
    alone.volumes = box_volumes(&alone);
    let (_, _, alone_corrected) = correct_on(&alone, &alone.box_boundary_weights(), kind);
    let offset = setup.neighbours.offsets()[first];
    let body_1 = &g.coefficients[offset..];
    assert_eq!(body_1.len(), alone_corrected.gradient.coefficients.len());
    let largest = body_1.iter().map(|a| a.norm()).fold(0.0, f64::max);
    let difference = body_1
        .iter()
        .zip(&alone_corrected.gradient.coefficients)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(
        difference <= 1e-9 * largest,
        "{kind}: body 1 differs from its own correction by {difference:.3e} (largest {largest:.3e})"
    );
}

#[test]
fn exact_correction_makes_each_of_two_bodies_compatible_in_2d() {
    check_two_bodies::<2>(0.05, GradientKind::Rsph1);
    check_two_bodies::<2>(0.05, GradientKind::Mls);
}

#[test]
fn exact_correction_makes_each_of_two_bodies_compatible_in_3d() {
    check_two_bodies::<3>(0.2, GradientKind::Rsph1);
}

/// A body too small to pin `D + 1` affinely independent nodes (two nodes beside a 2D box) is an
/// error that names it and its node count, not a panic. (No linearly consistent gradient exists
/// on such a body, so the pinning is called directly.)
#[test]
fn a_body_without_d_plus_one_nodes_in_general_position_is_refused() {
    let mut cloud =
        Setup::<2>::unit_box(0.1, jittered(1), BoundaryMode::Fitted, Volumes::Lattice).cloud;
    cloud.points.push(Point::<2>::new(3.0, 0.0));
    cloud.points.push(Point::<2>::new(3.1, 0.0));
    cloud.kinds.extend([NodeKind::Interior; 2]);
    let setup = Setup::from_cloud(cloud, Volumes::Lattice);
    let bodies = crate::neighbours::Bodies::new(&setup.neighbours);
    assert_eq!(bodies.count, 2);
    let e = crate::correction::pinned::pinned_nodes(&setup.cloud.points, &bodies);
    assert_eq!(
        e,
        Err(CorrectionError::Degenerate {
            body: 1,
            nodes: 2,
            needed: 3
        })
    );
    let message = e.unwrap_err().to_string();
    assert!(message.contains("body 1 (2 nodes)"), "{message}");
}
