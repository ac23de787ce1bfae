//! The approximate embedded correction: the matrix-free coupled `S` is the assembled one, the
//! corrected defect is `C + S μ` on every node, and the target is reached on every node.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::correction::approximate::CompatibilityOperator;
use crate::correction::metric::MatrixVolumeProducts;
use crate::operator::{compatibility, reverse_pairs};

/// The setup's uncorrected gradient of `kind` and its embedded compatibility vectors.
fn defect_of<const D: usize>(s: &Setup<D>, g: &Gradient<D>) -> Vec<Point<D>> {
    let reverse = reverse_pairs(&s.neighbours);
    let g_nodes = s.boundary.node_boundary_vectors(s.cloud.len());
    embedded_compatibility_vectors(g, &s.neighbours, &reverse, &s.matrix_volumes, &g_nodes)
}

fn operator<'a, const D: usize>(
    s: &'a Setup<D>,
    g: &'a Gradient<D>,
) -> CompatibilityOperator<'a, D, MatrixVolumeProducts<'a, D>> {
    CompatibilityOperator::new(
        &embedded(s, g, &[]),
        MatrixVolumeProducts::new(&s.matrix_volumes),
    )
}

fn random_field<const D: usize>(n: usize, seed: u64) -> Vec<Point<D>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| Point::<D>::from_fn(|_, _| rng.random_range(-1.0..1.0)))
        .collect()
}

fn max_norm<const D: usize>(v: &[Point<D>]) -> f64 {
    v.iter().map(|v| v.norm()).fold(0.0, f64::max)
}

#[test]
fn matrix_free_coupled_product_and_diagonal_equal_the_assembled_matrix() {
    let s = setup_2d(&disk(), 0.1, 4);
    let g = s.gradient(GradientKind::Mls);
    let c = defect_of(&s, &g);
    let assembled = CompatibilityMatrix::assemble(&embedded(&s, &g, &c)).unwrap();
    let n = s.cloud.len();
    // μ = 0 on the pinned nodes, whose rows and columns the assembled matrix lacks.
    let mu: Vec<Point<2>> = random_field::<2>(n, 7)
        .into_iter()
        .zip(&assembled.reduced)
        .map(|(m, slot)| if slot.is_some() { m } else { Point::zeros() })
        .collect();
    let op = operator(&s, &g);
    let (product, diagonal) = (op.apply(&mu), op.diagonal());
    let size = assembled.lower.nrows();
    let mut x = vec![0.0; size];
    for (j, slot) in assembled.reduced.iter().enumerate() {
        if let Some(k) = slot {
            x[2 * k..2 * k + 2].copy_from_slice(mu[j].as_slice());
        }
    }
    let (mut expected, mut expected_diagonal) = (vec![0.0; size], vec![0.0; size]);
    let lower = assembled.lower.as_ref();
    for col in 0..size {
        for (row, value) in lower.row_idx_of_col(col).zip(lower.val_of_col(col)) {
            expected[row] += value * x[col];
            if row == col {
                expected_diagonal[row] = *value;
            } else {
                expected[col] += value * x[row];
            }
        }
    }
    let scale = expected.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for (j, slot) in assembled.reduced.iter().enumerate() {
        let Some(k) = slot else { continue };
        for c in 0..2 {
            let (got, want) = (product[j][c], expected[2 * k + c]);
            assert!(
                (got - want).abs() <= 1e-12 * scale,
                "node {j}: {got} vs {want}"
            );
            let d = expected_diagonal[2 * k + c];
            assert!((diagonal[j][c] - d).abs() <= 1e-12 * d, "diagonal at {j}");
        }
    }
}

fn check_affine_defect<const D: usize>(label: &str, s: &Setup<D>) {
    let g = s.gradient(GradientKind::Rsph1);
    let c = defect_of(s, &g);
    let mu = random_field::<D>(s.cloud.len(), 9);
    let corrected = corrected_coefficients(&embedded(s, &g, &c), &mu);
    let direct = defect_of(s, &corrected);
    let s_mu = operator(s, &g).apply(&mu);
    let affine: Vec<Point<D>> = c.iter().zip(&s_mu).map(|(c, s)| c + s).collect();
    let scale = max_norm(&direct);
    let diff = direct
        .iter()
        .zip(&affine)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(diff <= 1e-12 * scale, "{label}: {diff:e} against {scale:e}");
}

/// For any `μ`, pinned nodes included, the defect of the corrected operator is `C + S μ`:
/// what lets the iteration stop on every node's defect without forming `∇̃`.
#[test]
fn corrected_embedded_defect_is_c_plus_s_mu_on_every_node() {
    check_affine_defect("disk", &setup_2d(&disk(), 0.07, 2));
    check_affine_defect("ball", &setup_3d(&ball(), 0.2, 3, 4));
}

fn check_target<const D: usize>(label: &str, s: &Setup<D>, kind: GradientKind) {
    let g = s.gradient(kind);
    let c = defect_of(s, &g);
    let v = &s.cells.volumes;
    let before = compatibility(&c, v).l2;
    for tolerance in [1.0, 1e-3 * before] {
        let r = correct_approximate(&embedded(s, &g, &c), tolerance, 10_000, Solver::default())
            .unwrap();
        let after = compatibility(&defect_of(s, &r.gradient), v).l2;
        let consistency = r
            .gradient
            .max_consistency_error(&s.neighbours, &s.cloud.points);
        eprintln!(
            "{label} {kind}: ‖∇*1‖ {before:.3e} → {after:.3e} (target {tolerance:.1e}) in {} \
             iterations, consistency {consistency:.1e}",
            r.iterations.unwrap()
        );
        assert!(
            r.converged && after <= tolerance,
            "{label} {kind}: {after:e}"
        );
        let reported = r.compat_error_l2.unwrap();
        assert!(
            (after - reported).abs() <= 1e-8 * before,
            "{label} {kind}: reported {reported:e}, measured {after:e}",
        );
        assert!(consistency <= 1e-10, "{label} {kind}: {consistency:e}");
    }
}

#[test]
fn approximate_embedded_correction_reaches_the_target_on_every_node() {
    let disk = setup_2d(&disk(), 0.04, 1);
    let ball = setup_3d(&ball(), 0.125, 3, 4);
    for kind in [GradientKind::Rsph1, GradientKind::Mls] {
        check_target("disk", &disk, kind);
        check_target("ball", &ball, kind);
    }
}

/// On more nodes than one chunk of the reductions (2048), so the partial sums are split.
#[test]
fn approximate_embedded_correction_is_independent_of_the_thread_count() {
    let s = setup_2d(&disk(), 0.0125, 2);
    assert!(s.cloud.len() > 2048, "{} nodes", s.cloud.len());
    let g = s.gradient(GradientKind::Rsph1);
    let c = defect_of(&s, &g);
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                correct_approximate(&embedded(&s, &g, &c), 0.3, 10_000, Solver::default()).unwrap()
            })
    };
    let (one, three) = (run(1), run(3));
    assert!(one.iterations.unwrap() > 1);
    assert_eq!(one, three);
}
