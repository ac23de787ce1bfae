//! Patch tests of linear elasticity: a uniform strain field is reproduced to round-off iff the
//! gradient is compatible.

mod common;

use common::{embedded_disk, fitted_box, only_the_corrected_passes, Fixture};
use nalgebra::SMatrix;
use nodal_core::operator::GradientKind;
use nodal_core::Point;
use nodal_elliptic::{
    solve, DirichletMethod, Elasticity, LinearElasticity, LinearSolver, Material, VectorCondition,
};

/// `∇u`: 2D `u = (0.01x + 0.002y, −0.003x + 0.004y)`, 3D an arbitrary constant matrix.
fn displacement_gradient<const D: usize>() -> SMatrix<f64, D, D> {
    let a = [
        [0.01, 0.002, -0.001],
        [-0.003, 0.004, 0.002],
        [0.0015, -0.002, 0.003],
    ];
    SMatrix::<f64, D, D>::from_fn(|r, c| a[r][c])
}

fn exact<const D: usize>(x: &Point<D>) -> Point<D> {
    displacement_gradient::<D>() * x
}

fn material(model: Elasticity) -> Material {
    Material {
        young: 210.0,
        poisson: 0.3,
        model,
    }
}

/// Fixed displacement where `dirichlet(x_b)`, traction `σ n_b` elsewhere; max nodal error over
/// max displacement.
fn patch<const D: usize>(
    f: &Fixture<D>,
    material: Material,
    method: DirichletMethod,
    dirichlet: impl Fn(&Point<D>) -> bool,
) -> f64 {
    let g = displacement_gradient::<D>();
    let stress = material.stress_of_gradient(&g);
    let b = &f.boundary;
    let conditions: Vec<VectorCondition<D>> = (0..b.len())
        .map(|s| {
            if dirichlet(&b.position[s]) {
                VectorCondition::displacement(exact(&b.position[s]))
            } else {
                VectorCondition::traction(stress * b.normal[s])
            }
        })
        .collect();
    let body = vec![Point::<D>::zeros(); f.cloud.points.len()];
    let problem = LinearElasticity {
        material,
        body_force: &body,
        conditions: &conditions,
        dirichlet: method,
    };
    let solution = solve(&problem, &f.disc(), LinearSolver::Auto).unwrap();
    assert!(
        solution.report.residual_rel < 1e-10,
        "{:?}",
        solution.report
    );
    let scale = f
        .cloud
        .points
        .iter()
        .map(|x| exact(x).norm())
        .fold(0.0, f64::max);
    let error = f
        .cloud
        .points
        .iter()
        .zip(&solution.u)
        .map(|(x, u)| (u - exact(x)).norm())
        .fold(0.0, f64::max);
    error / scale
}

fn on_left<const D: usize>(x: &Point<D>) -> bool {
    x[0] < 1e-9
}

#[test]
fn fitted_square_patch_test() {
    for model in [Elasticity::PlaneStrain, Elasticity::PlaneStress] {
        only_the_corrected_passes(&format!("{model:?}"), |corrected| {
            patch(
                &fitted_box::<2>(0.1, 5, GradientKind::Rsph1, corrected),
                material(model),
                DirichletMethod::Strong,
                on_left,
            )
        });
    }
    let corrected = fitted_box::<2>(0.1, 6, GradientKind::Mls, true);
    let nitsche = DirichletMethod::Nitsche { penalty: 20.0 };
    let e = patch(
        &corrected,
        material(Elasticity::PlaneStrain),
        nitsche,
        on_left,
    );
    assert!(e <= 1e-9, "Nitsche corrected: {e:.3e}");
}

#[test]
fn fitted_cube_patch_test() {
    let m = material(Elasticity::ThreeD);
    only_the_corrected_passes("3D", |corrected| {
        patch(
            &fitted_box::<3>(0.25, 7, GradientKind::Mls, corrected),
            m,
            DirichletMethod::Strong,
            on_left,
        )
    });
}

#[test]
fn embedded_disk_patch_test_nitsche() {
    let nitsche = DirichletMethod::Nitsche { penalty: 20.0 };
    let right = |x: &Point<2>| x[0] >= 0.5;
    let m = material(Elasticity::PlaneStress);
    only_the_corrected_passes("embedded", |corrected| {
        patch(
            &embedded_disk(0.05, 8, GradientKind::Mls, corrected),
            m,
            nitsche,
            right,
        )
    });
}
