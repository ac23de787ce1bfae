//! Patch tests of diffusion: an affine `u` is reproduced to round-off iff the gradient is
//! compatible (`docs/theory.md` §1).

mod common;

use common::{embedded_disk, fitted_box, only_the_corrected_passes, Fixture};
use nodal_core::operator::GradientKind;
use nodal_core::Point;
use nodal_elliptic::norms::max_relative;
use nodal_elliptic::{
    solve, BoundarySamples, Diffusion, DirichletMethod, LinearSolver, ScalarCondition,
};

const K: f64 = 1.7;

/// `u = 1 + 2x − 3y (+ 0.5z)`.
fn slope<const D: usize>() -> Point<D> {
    Point::<D>::from_fn(|d, _| [2.0, -3.0, 0.5][d])
}

fn exact<const D: usize>(x: &Point<D>) -> f64 {
    1.0 + slope::<D>().dot(x)
}

/// The conditions of the affine patch: the exact value where `dirichlet(x)`, its flux
/// `k ∇u·n` elsewhere.
fn affine_conditions<const D: usize>(
    b: &BoundarySamples<D>,
    dirichlet: impl Fn(&Point<D>) -> bool,
) -> Vec<ScalarCondition> {
    (0..b.len())
        .map(|s| {
            if dirichlet(&b.position[s]) {
                ScalarCondition::Dirichlet(exact(&b.position[s]))
            } else {
                ScalarCondition::Neumann(K * slope::<D>().dot(&b.normal[s]))
            }
        })
        .collect()
}

/// Dirichlet where `dirichlet(x_b)`, Neumann `g = k ∇u·n_b` elsewhere; max relative error.
fn patch<const D: usize>(
    f: &Fixture<D>,
    method: DirichletMethod,
    solver: LinearSolver,
    dirichlet: impl Fn(&Point<D>) -> bool,
) -> f64 {
    let conditions = affine_conditions(&f.boundary, dirichlet);
    let source = vec![0.0; f.cloud.points.len()];
    let problem = Diffusion {
        conductivity: K,
        source: &source,
        conditions: &conditions,
        dirichlet: method,
    };
    let solution = solve(&problem, &f.disc(), solver).unwrap();
    assert!(
        solution.report.residual_rel < 1e-10,
        "{:?}",
        solution.report
    );
    let u_exact: Vec<f64> = f.cloud.points.iter().map(exact).collect();
    max_relative(&solution.u, &u_exact)
}

fn on_left<const D: usize>(x: &Point<D>) -> bool {
    x[0] < 1e-9
}

#[test]
fn fitted_square_patch_test_strong() {
    for kind in [GradientKind::Rsph1, GradientKind::Mls] {
        only_the_corrected_passes(&format!("{kind:?}"), |corrected| {
            patch(
                &fitted_box::<2>(0.1, 1, kind, corrected),
                DirichletMethod::Strong,
                LinearSolver::Cholesky,
                on_left,
            )
        });
    }
}

#[test]
fn fitted_square_patch_test_nitsche_lu_and_cg() {
    let f = fitted_box::<2>(0.1, 2, GradientKind::Mls, true);
    let nitsche = DirichletMethod::Nitsche { penalty: 20.0 };
    let e = patch(&f, nitsche, LinearSolver::Lu, on_left);
    assert!(e <= 1e-9, "Nitsche/LU: {e:.3e}");
    let cg = LinearSolver::ConjugateGradient {
        tolerance: 1e-13,
        max_iterations: 5000,
    };
    let e = patch(&f, DirichletMethod::Strong, cg, on_left);
    assert!(e <= 1e-9, "strong/CG: {e:.3e}");
}

#[test]
fn fitted_cube_patch_test() {
    only_the_corrected_passes("3D", |corrected| {
        patch(
            &fitted_box::<3>(0.25, 3, GradientKind::Rsph1, corrected),
            DirichletMethod::Strong,
            LinearSolver::Auto,
            on_left,
        )
    });
}

#[test]
fn embedded_disk_patch_test_nitsche() {
    let nitsche = DirichletMethod::Nitsche { penalty: 20.0 };
    let right = |x: &Point<2>| x[0] >= 0.5;
    only_the_corrected_passes("embedded", |corrected| {
        patch(
            &embedded_disk(0.05, 4, GradientKind::Mls, corrected),
            nitsche,
            LinearSolver::Auto,
            right,
        )
    });
}

/// Strong Dirichlet on `x = 0`: the reaction `Σ (K u − f)` on the constrained nodes balances the
/// Neumann loads, `= Σ_{b ∈ Dirichlet} k ∇u·Γ_b` (since `K 1 = 0` and `Σ_b Γ_b = 0`).
#[test]
fn reaction_balances_the_neumann_loads() {
    let f = fitted_box::<2>(0.1, 9, GradientKind::Mls, true);
    let b = &f.boundary;
    let left: Vec<usize> = (0..b.len()).filter(|&s| on_left(&b.position[s])).collect();
    let conditions = affine_conditions(b, on_left);
    let source = vec![0.0; f.cloud.points.len()];
    let problem = Diffusion {
        conductivity: K,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let solution = solve(&problem, &f.disc(), LinearSolver::Auto).unwrap();
    let nodes: Vec<usize> = left.iter().map(|&s| b.node[s] as usize).collect();
    let expected: f64 = left
        .iter()
        .map(|&s| K * b.measure[s] * slope::<2>().dot(&b.normal[s]))
        .sum();
    let reaction = solution.reaction(&nodes);
    assert!(
        (reaction - expected).abs() <= 1e-9 * expected.abs(),
        "reaction {reaction} vs {expected}"
    );
    assert!(
        (expected + 2.0 * K).abs() < 0.05 * K,
        "flux through x = 0: {expected}"
    );
    assert!(solution.energy > 0.0);
}
