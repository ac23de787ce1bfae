//! Ill-posed problems and misuse are detected before solving.

mod common;

use common::{embedded_disk, fitted_box};
use nodal_core::operator::GradientKind;
use nodal_core::Point;
use nodal_elliptic::{
    Diffusion, DirichletMethod, Elasticity, EllipticError, LinearElasticity, LinearSolver,
    Material, ScalarCondition, VectorCondition,
};

const MATERIAL: Material = Material {
    young: 1.0,
    poisson: 0.25,
    model: Elasticity::PlaneStrain,
};

#[test]
fn diffusion_without_dirichlet_is_rejected() {
    let f = fitted_box::<2>(0.2, 1, GradientKind::Mls, false);
    let conditions = vec![ScalarCondition::Neumann(0.0); f.boundary.len()];
    let source = vec![1.0; f.points.len()];
    let problem = Diffusion {
        conductivity: 1.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let e = problem.solve(&f.disc(), LinearSolver::Auto).unwrap_err();
    assert_eq!(e, EllipticError::NoDirichlet);
    assert!(e.to_string().contains("up to a constant"), "{e}");
}

/// Elasticity on the fitted square with `fix(b)` giving the fixed components of sample `b`.
fn elasticity_error(fix: impl Fn(usize, &Point<2>) -> [Option<f64>; 2]) -> EllipticError {
    let f = fitted_box::<2>(0.2, 2, GradientKind::Mls, false);
    let conditions: Vec<VectorCondition<2>> = (0..f.boundary.len())
        .map(|b| VectorCondition {
            fixed: fix(b, &f.boundary.position[b]),
            traction: Point::<2>::zeros(),
        })
        .collect();
    let body = vec![Point::<2>::from([0.0, -1.0]); f.points.len()];
    let problem = LinearElasticity {
        material: MATERIAL,
        body_force: &body,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    problem.solve(&f.disc(), LinearSolver::Auto).unwrap_err()
}

#[test]
fn elasticity_with_one_fixed_node_leaves_the_rotation_free() {
    let e = elasticity_error(|b, _| {
        if b == 0 {
            [Some(0.0), Some(0.0)]
        } else {
            [None, None]
        }
    });
    assert_eq!(e, EllipticError::RigidModesFree { free: 1, modes: 3 });
    println!("{e}");
}

#[test]
fn elasticity_with_only_x_fixed_on_a_line_leaves_a_translation_free() {
    let e = elasticity_error(|_, x| {
        if x[0] < 1e-9 {
            [Some(0.0), None]
        } else {
            [None, None]
        }
    });
    assert_eq!(e, EllipticError::RigidModesFree { free: 1, modes: 3 });
}

#[test]
fn elasticity_without_constraints_leaves_all_modes_free() {
    let e = elasticity_error(|_, _| [None, None]);
    assert_eq!(e, EllipticError::RigidModesFree { free: 3, modes: 3 });
}

#[test]
fn model_must_fit_the_dimension() {
    let f = fitted_box::<3>(0.34, 3, GradientKind::Mls, false);
    let conditions =
        vec![VectorCondition::<3>::displacement(Point::<3>::zeros()); f.boundary.len()];
    let body = vec![Point::<3>::zeros(); f.points.len()];
    let problem = LinearElasticity {
        material: MATERIAL,
        body_force: &body,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let e = problem.solve(&f.disc(), LinearSolver::Auto).unwrap_err();
    assert!(
        matches!(
            e,
            EllipticError::ModelDimension {
                needed: 2,
                dimension: 3,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn strong_dirichlet_off_the_nodes_is_rejected() {
    let f = embedded_disk(0.1, 4, GradientKind::Mls, false);
    let conditions = vec![ScalarCondition::Dirichlet(0.0); f.boundary.len()];
    let source = vec![1.0; f.points.len()];
    let problem = Diffusion {
        conductivity: 1.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let e = problem.solve(&f.disc(), LinearSolver::Auto).unwrap_err();
    assert!(
        matches!(e, EllipticError::StrongDirichletOffNode { sample: 0, .. }),
        "{e}"
    );
    println!("{e}");
}

#[test]
fn conflicting_strong_values_are_rejected() {
    let mut f = fitted_box::<2>(0.2, 5, GradientKind::Mls, false);
    // A second sample on the first boundary node, with another value.
    let b = &mut f.boundary;
    b.node.push(b.node[0]);
    b.position.push(b.position[0]);
    b.normal.push(b.normal[0]);
    b.measure.push(b.measure[0]);
    let mut conditions = vec![ScalarCondition::Natural; b.len()];
    conditions[0] = ScalarCondition::Dirichlet(1.0);
    *conditions.last_mut().unwrap() = ScalarCondition::Dirichlet(2.0);
    let source = vec![0.0; f.points.len()];
    let problem = Diffusion {
        conductivity: 1.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let e = problem.solve(&f.disc(), LinearSolver::Auto).unwrap_err();
    assert!(
        matches!(e, EllipticError::ConflictingDirichlet { first: 0, .. }),
        "{e}"
    );
}

#[test]
fn bad_parameters_are_rejected() {
    let f = fitted_box::<2>(0.2, 6, GradientKind::Mls, false);
    let conditions = vec![ScalarCondition::Dirichlet(0.0); f.boundary.len()];
    let source = vec![0.0; f.points.len()];
    let mut problem = Diffusion {
        conductivity: -1.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    assert!(matches!(
        problem.solve(&f.disc(), LinearSolver::Auto),
        Err(EllipticError::InvalidParameter { .. })
    ));
    problem.conductivity = 1.0;
    problem.dirichlet = DirichletMethod::Nitsche { penalty: 0.0 };
    assert!(matches!(
        problem.solve(&f.disc(), LinearSolver::Auto),
        Err(EllipticError::InvalidParameter { .. })
    ));
    problem.dirichlet = DirichletMethod::Strong;
    let short = &source[1..];
    problem.source = short;
    assert!(matches!(
        problem.solve(&f.disc(), LinearSolver::Auto),
        Err(EllipticError::LengthMismatch { what: "source", .. })
    ));
}
