//! The approximate correction: the defect is affine in `μ` with the matrix `S`, the target is
//! reached, the reported defect is the true one, and linear consistency is kept.

use super::exact::box_volumes;
use super::*;
use crate::correction::approximate::operator::CompatibilityOperator;
use crate::correction::metric::SquaredVolumes;

/// A fitted jittered unit box with the exact boundary weights and volumes of the geometric
/// precondition, a base gradient and its compatibility vectors.
pub(super) struct Case<const D: usize> {
    pub(super) setup: Setup<D>,
    gamma: Vec<Point<D>>,
    pub(super) base: Gradient<D>,
    reverse: Vec<usize>,
    pub(super) c: Vec<Point<D>>,
}

impl<const D: usize> Case<D> {
    pub(super) fn new(h: f64, seed: u64, kind: GradientKind) -> Self {
        let mut setup =
            Setup::<D>::unit_box(h, jittered(seed), BoundaryMode::Fitted, Volumes::Lattice);
        setup.volumes = box_volumes(&setup);
        let gamma = setup.box_boundary_weights();
        let base = setup.gradient(kind);
        let reverse = reverse_pairs(&setup.neighbours);
        let c = compatibility_vectors(&base, &setup.neighbours, &reverse, &setup.volumes, &gamma);
        Self {
            setup,
            gamma,
            base,
            reverse,
            c,
        }
    }

    /// The input of the corrections: the fitted box and its base gradient.
    pub(super) fn input(&self) -> CorrectionInput<'_, D> {
        fitted(&self.setup, &self.base, &self.c)
    }

    fn operator(&self) -> CompatibilityOperator<'_, D, SquaredVolumes<'_>> {
        CompatibilityOperator::new(&self.input(), SquaredVolumes(&self.setup.volumes))
    }

    pub(super) fn correct(
        &self,
        tolerance: f64,
        max_iterations: usize,
        solver: Solver,
    ) -> Correction<D> {
        correct_approximate(&self.input(), tolerance, max_iterations, solver).unwrap()
    }

    /// `C̃` of a gradient, recomputed from scratch.
    fn defect(&self, g: &Gradient<D>) -> Vec<Point<D>> {
        let s = &self.setup;
        compatibility_vectors(g, &s.neighbours, &self.reverse, &s.volumes, &self.gamma)
    }
}

fn check_affine_defect<const D: usize>(h: f64, kind: GradientKind) {
    let case = Case::<D>::new(h, 7, kind);
    let s = &case.setup;
    let mu = random_vectors::<D>(s.cloud.len(), 11);
    let corrected = corrected_coefficients(&case.input(), &mu);
    let s_mu = case.operator().apply(&mu);
    let c_tilde = case.defect(&corrected);
    let scale = s_mu.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for j in 0..s.cloud.len() {
        let predicted = case.c[j] + s_mu[j];
        assert!(
            (c_tilde[j] - predicted).norm() <= 1e-12 * scale,
            "{kind} node {j}: C̃ {:?}, C + Sμ {predicted:?}",
            c_tilde[j]
        );
    }
}

#[test]
fn corrected_defect_is_c_plus_s_mu() {
    check_affine_defect::<2>(0.1, GradientKind::Rsph1);
    check_affine_defect::<2>(0.1, GradientKind::Mls);
    check_affine_defect::<3>(0.25, GradientKind::Mls);
}

#[test]
fn matrix_free_product_and_diagonal_equal_the_assembled_matrix() {
    let case = Case::<2>::new(0.1, 3, GradientKind::Mls);
    let s = &case.setup;
    let assembled = CompatibilityMatrix::assemble(&case.input()).unwrap();
    let n = s.cloud.len();
    let x = random_scalars(n, 5);
    // μ = 0 on the pinned nodes, whose rows and columns the assembled matrix lacks.
    let mu: Vec<Point<2>> = (0..n)
        .map(|j| match assembled.reduced[j] {
            Some(_) => Point::<2>::new(x[j], -x[j]),
            None => Point::<2>::zeros(),
        })
        .collect();
    let operator = case.operator();
    let product = operator.apply(&mu);
    let diagonal: Vec<f64> = operator.diagonal().iter().map(|d| d[0]).collect();
    let size = assembled.lower.nrows();
    let mut expected = vec![0.0; size];
    let mut expected_diagonal = vec![0.0; size];
    let reduced_x: Vec<f64> = {
        let mut v = vec![0.0; size];
        for (j, slot) in assembled.reduced.iter().enumerate() {
            if let Some(k) = slot {
                v[*k] = x[j];
            }
        }
        v
    };
    let lower = assembled.lower.as_ref();
    for col in 0..size {
        for (row, value) in lower.row_idx_of_col(col).zip(lower.val_of_col(col)) {
            expected[row] += value * reduced_x[col];
            if row != col {
                expected[col] += value * reduced_x[row];
            } else {
                expected_diagonal[row] = *value;
            }
        }
    }
    let scale = expected.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for (j, slot) in assembled.reduced.iter().enumerate() {
        if let Some(k) = slot {
            assert!(
                (product[j][0] - expected[*k]).abs() <= 1e-12 * scale,
                "node {j}"
            );
            assert!(
                (product[j][1] + expected[*k]).abs() <= 1e-12 * scale,
                "node {j}"
            );
            let d = expected_diagonal[*k];
            assert!((diagonal[j] - d).abs() <= 1e-12 * d, "diagonal at {j}");
        }
    }
}

/// Every method with every preconditioner.
pub(super) fn solvers() -> Vec<Solver> {
    [Krylov::ConjugateGradient, Krylov::ConjugateResidual]
        .into_iter()
        .flat_map(|method| {
            [Preconditioner::Identity, Preconditioner::Jacobi]
                .into_iter()
                .map(move |preconditioner| Solver {
                    method,
                    preconditioner,
                })
        })
        .collect()
}

fn check_target<const D: usize>(
    h: f64,
    seed: u64,
    kind: GradientKind,
    tolerance: f64,
    max_iterations: usize,
) {
    let case = Case::<D>::new(h, seed, kind);
    let s = &case.setup;
    let before = compatibility(&case.c, &s.volumes).l2;
    for solver in solvers() {
        let result = case.correct(tolerance, max_iterations, solver);
        let (reached, iterations) = (result.compat_error_l2.unwrap(), result.iterations.unwrap());
        assert!(
            result.converged && reached <= tolerance,
            "{kind} {solver:?}: ‖∇̃*1‖ {reached:.3e} > {tolerance:.1e} after {iterations} \
             iterations",
        );
        assert!(iterations > 0 || before <= tolerance);
        let recomputed = compatibility(&case.defect(&result.gradient), &s.volumes).l2;
        assert!(
            (recomputed - reached).abs() <= 1e-9 * before,
            "{kind}: reported {reached:.6e}, recomputed {recomputed:.6e}",
        );
        let consistency = result
            .gradient
            .max_consistency_error(&s.neighbours, &s.cloud.points);
        assert!(
            consistency <= 1e-10,
            "{kind}: consistency {consistency:.3e}"
        );
        assert_eq!(
            result.gradient.coefficients.len(),
            case.base.coefficients.len()
        );
    }
}

#[test]
fn approximate_correction_reaches_the_target_in_2d() {
    for kind in [GradientKind::Rsph1, GradientKind::Mls] {
        check_target::<2>(0.05, 1, kind, 1.0, 200);
        check_target::<2>(0.05, 2, kind, 0.1, 400);
    }
}

#[test]
fn approximate_correction_reaches_the_target_in_3d() {
    check_target::<3>(0.2, 3, GradientKind::Rsph1, 0.1, 200);
    check_target::<3>(0.2, 4, GradientKind::Mls, 0.1, 200);
}

#[test]
fn approximate_correction_reaches_round_off_relative_targets() {
    let case = Case::<2>::new(0.1, 5, GradientKind::Mls);
    let before = compatibility(&case.c, &case.setup.volumes).l2;
    for solver in solvers() {
        let result = case.correct(1e-8 * before, 2000, solver);
        assert!(
            result.converged,
            "{solver:?}: {:.3e}",
            result.compat_error_l2.unwrap() / before
        );
    }
}

#[test]
fn iteration_stops_at_the_limit_and_says_so() {
    let case = Case::<2>::new(0.05, 1, GradientKind::Rsph1);
    let result = case.correct(1e-12, 5, Solver::default());
    assert!(!result.converged);
    assert_eq!(result.iterations, Some(5));
    let before = compatibility(&case.c, &case.setup.volumes).l2;
    assert!(result.compat_error_l2.unwrap() < before);
}

#[test]
fn approximate_correction_is_independent_of_the_thread_count() {
    let case = Case::<2>::new(0.05, 2, GradientKind::Mls);
    let run = |threads: usize, solver: Solver| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| case.correct(0.1, 400, solver))
    };
    for solver in solvers() {
        assert_eq!(run(1, solver), run(3, solver), "{solver:?}");
    }
}

#[test]
fn approximate_correction_rejects_a_gradient_that_is_not_linearly_consistent() {
    let case = Case::<2>::new(0.1, 1, GradientKind::Sph);
    let e = correct_approximate(&case.input(), 1.0, 10, Solver::default());
    assert!(
        matches!(e, Err(CorrectionError::NotLinearlyConsistent { .. })),
        "{e:?}"
    );
}
