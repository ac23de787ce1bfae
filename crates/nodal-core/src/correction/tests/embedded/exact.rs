//! The embedded defect and its exact correction: defect to round-off, linear consistency kept,
//! the patch test of the embedded Stokes identity.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::operator::{compatibility, reverse_pairs};

/// `Σ_b s_b |u_{i(b)}|`, the scale of the boundary side of the identity.
fn patch_scale_of<const D: usize>(boundary: &BoundaryPoints<D>, u: &[f64]) -> f64 {
    boundary
        .inside
        .iter()
        .zip(&boundary.measure)
        .map(|(&i, m)| m.abs() * u[i as usize].abs())
        .sum()
}

fn max_norm<const D: usize>(c: &[Point<D>]) -> f64 {
    c.iter().map(|v| v.norm()).fold(0.0, f64::max)
}

fn check<const D: usize>(label: &str, s: &Setup<D>, kind: GradientKind) {
    let (points, nb) = (&s.cloud.points, &s.neighbours);
    let n = points.len();
    let base = s.gradient(kind);
    let reverse = reverse_pairs(nb);
    let g_nodes = s.boundary.node_boundary_vectors(n);
    let c = embedded_compatibility_vectors(&base, nb, &reverse, &s.matrix_volumes, &g_nodes);
    let before = compatibility(&c, &s.cells.volumes);

    // C_j against the two sides of the identity for a random field.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let direct = stokes_residual(&base, nb, &s.matrix_volumes, &s.boundary, &u);
    let from_c: Point<D> = c.iter().zip(&u).map(|(cj, uj)| cj * *uj).sum();
    let scale = max_norm(&c) * (n as f64).sqrt();
    assert!((direct - from_c).norm() <= 1e-12 * scale, "{label} {kind}");

    let corrected = correct_exact(&embedded(s, &base, &c), None).unwrap();
    let g = &corrected.gradient;
    let c_after = embedded_compatibility_vectors(g, nb, &reverse, &s.matrix_volumes, &g_nodes);
    let after = compatibility(&c_after, &s.cells.volumes);
    let relative = max_norm(&c_after) / max_norm(&c);
    let consistency = g.max_consistency_error(nb, points);
    // Patch test of the Neumann weak form: for affine u (∇̃u = a exactly, flux g_b = a·n_b) and
    // any test field v, Σ_i V_i ∇̃_i u·∇̃_i v − Σ_b s_b g_b v_b = a·Σ_j C̃_j v_j with the
    // extrapolated v_b = v_i + ∇̃_i v·(x_b − x_i): zero for every v iff compatible.
    let slope = Point::<D>::from_fn(|k, _| 1.0 + 0.5 * k as f64);
    let affine: Vec<f64> = points.iter().map(|x| slope.dot(x) + 0.3).collect();
    let patch_of = |g: &Gradient<D>| {
        let gu = g.apply(nb, &affine);
        let gv = g.apply(nb, &u);
        let volume: f64 = (0..n).map(|i| s.cells.volumes[i] * gu[i].dot(&gv[i])).sum();
        let (boundary, scale) = (0..s.boundary.len()).fold((0.0, 0.0), |(sum, sc), b| {
            let i = s.boundary.inside[b] as usize;
            let vb = u[i] + gv[i].dot(&(s.boundary.position[b] - points[i]));
            let term = s.boundary.measure[b] * slope.dot(&s.boundary.normal[b]) * vb;
            (sum + term, sc + term.abs())
        });
        (volume - boundary).abs() / scale
    };
    let (patch_before, patch) = (patch_of(&base), patch_of(g));
    eprintln!(
        "{label} {kind}: ‖∇*1‖ {:.3e} → {:.3e}, max {:.3e} → {:.3e} (rel {relative:.1e}), \
         consistency {consistency:.1e}, patch {:.1e} → {:.1e}, nnz(S) {}",
        before.l2,
        after.l2,
        before.max,
        after.max,
        patch_before,
        patch,
        corrected.matrix_nonzeros.unwrap()
    );
    assert!(before.l2 > 1.0, "{label} {kind}: defect before {before:?}");
    assert!(relative <= 1e-10, "{label} {kind}: {relative:e}");
    assert!(consistency <= 1e-10, "{label} {kind}: {consistency:e}");
    assert!(patch_before > 1e-6, "{label} {kind}: {patch_before:e}");
    assert!(patch <= 1e-12, "{label} {kind}: {patch:e}");
    // For affine u the identity holds before any correction: it is the geometric precondition.
    let identity = stokes_residual(&base, nb, &s.matrix_volumes, &s.boundary, &affine).norm();
    assert!(
        identity <= 1e-12 * patch_scale_of(&s.boundary, &affine),
        "{label}: {identity:e}"
    );
    assert_eq!(g.coefficients.len(), base.coefficients.len());
    let ones = vec![1.0; n];
    assert!(g.apply(nb, &ones).iter().all(|v| v.norm() == 0.0));
}

#[test]
fn embedded_correction_on_the_disk() {
    let s = setup_2d(&disk(), 0.04, 1);
    for kind in [GradientKind::Rsph1, GradientKind::Mls] {
        check("disk", &s, kind);
    }
}

#[test]
fn embedded_correction_on_the_plate_with_a_hole() {
    let s = setup_2d(&plate(), 0.05, 2);
    for kind in [GradientKind::Rsph1, GradientKind::Mls] {
        check("plate", &s, kind);
    }
}

#[test]
fn embedded_correction_on_the_ball() {
    let s = setup_3d(&ball(), 0.125, 3, 4);
    for kind in [GradientKind::Rsph1, GradientKind::Mls] {
        check("ball", &s, kind);
    }
}

#[test]
fn matrix_volumes_are_healthy() {
    let s = setup_2d(&disk(), 0.04, 4);
    let offsets = s.boundary.offsets(s.cloud.len());
    let mut worst = 0.0_f64;
    for (i, m) in s.matrix_volumes.iter().enumerate() {
        let v = s.cells.volumes[i];
        if offsets[i + 1] == offsets[i] {
            assert_eq!(*m, SMatrix::<f64, 2, 2>::identity() * v);
        }
        let eig = m.symmetric_part().symmetric_eigenvalues();
        worst = worst.max(eig.max() / eig.min());
        assert!(eig.min() > 0.0, "node {i}: {eig:?}");
    }
    eprintln!("disk: worst eigenvalue ratio of sym(M_i) {worst:.2}");
}

#[test]
fn fitted_limit_matches_the_decoupled_correction() {
    // With M_i = V_i I the coupled system is D copies of the fitted one: same corrected
    // operator as `correct_exact` for the same defect (here the fitted defect with the nodes'
    // Voronoi Γ_i, whose precondition holds exactly in 2D).
    let s = setup_2d(&disk(), 0.05, 5);
    let base = s.gradient(GradientKind::Mls);
    let nb = &s.neighbours;
    let reverse = reverse_pairs(nb);
    let v = &s.cells.volumes;
    let gamma = &s.cells.boundary;
    let c = crate::operator::compatibility_vectors(&base, nb, &reverse, v, gamma);
    let m: Vec<SMatrix<f64, 2, 2>> = v.iter().map(|v| SMatrix::identity() * *v).collect();
    let fitted_input = CorrectionInput {
        matrix_volumes: None,
        ..embedded(&s, &base, &c)
    };
    let coupled_input = fitted_input.with_matrix_volumes(&m);
    let coupled = correct_exact(&coupled_input, None).unwrap();
    let fitted = correct_exact(&fitted_input, None).unwrap();
    let scale = max_norm(&fitted.gradient.coefficients);
    let diff = coupled
        .gradient
        .coefficients
        .iter()
        .zip(&fitted.gradient.coefficients)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(diff <= 1e-8 * scale, "{diff:e} vs {scale:e}");
}

/// Timings on about 10⁴ nodes (disk, `h = 0.0067`); run with
/// `cargo test --release -p nodal-core embedded_timings -- --ignored --nocapture`.
#[test]
#[ignore = "heavy: about 10^4 nodes, run in release"]
fn embedded_timings() {
    use std::time::Instant;
    let domain = disk();
    let t = Instant::now();
    let s = setup_2d(&domain, 0.0067, 8);
    let setup = t.elapsed();
    let t = Instant::now();
    let base = s.gradient(GradientKind::Mls);
    let reverse = reverse_pairs(&s.neighbours);
    let g_nodes = s.boundary.node_boundary_vectors(s.cloud.len());
    let c =
        embedded_compatibility_vectors(&base, &s.neighbours, &reverse, &s.matrix_volumes, &g_nodes);
    let defect = t.elapsed();
    let t = Instant::now();
    let corrected = correct_exact(&embedded(&s, &base, &c), None).unwrap();
    let correction = t.elapsed();
    let c_after = embedded_compatibility_vectors(
        &corrected.gradient,
        &s.neighbours,
        &reverse,
        &s.matrix_volumes,
        &g_nodes,
    );
    eprintln!(
        "N = {}, B = {}, cloud+stencils+Voronoi+boundary points {setup:.2?}, gradient+defect \
         {defect:.2?}, correction {correction:.2?} (nnz S {}), rel defect after {:.1e}, gap before {:?}",
        s.cloud.len(),
        s.boundary.len(),
        corrected.matrix_nonzeros.unwrap(),
        max_norm(&c_after) / max_norm(&c),
        s.raw.precondition_gap(&s.bodies, &s.cells.volumes),
    );
    assert!(max_norm(&c_after) <= 1e-10 * max_norm(&c));
}
