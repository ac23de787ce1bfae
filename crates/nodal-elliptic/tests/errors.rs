//! Ill-posed problems and misuse are detected before solving.

mod common;

use common::{embedded_disk, fitted_box};
use nodal_core::operator::GradientKind;
use nodal_core::Point;
use nodal_elliptic::{
    solve, Diffusion, DirichletMethod, Elasticity, EllipticError, LinearElasticity, LinearSolver,
    Material, ScalarCondition, VectorCondition,
};

const MATERIAL: Material = Material {
    young: 1.0,
    poisson: 0.25,
    model: Elasticity::PlaneStrain,
};

/// Unit-conductivity diffusion with the Dirichlet values imposed strongly.
fn strong_diffusion<'a>(source: &'a [f64], conditions: &'a [ScalarCondition]) -> Diffusion<'a> {
    Diffusion {
        conductivity: 1.0,
        source,
        conditions,
        dirichlet: DirichletMethod::Strong,
    }
}

#[test]
fn diffusion_without_dirichlet_is_rejected() {
    let f = fitted_box::<2>(0.2, 1, GradientKind::Mls, false);
    let conditions = vec![ScalarCondition::Neumann(0.0); f.boundary.len()];
    let source = vec![1.0; f.cloud.points.len()];
    let problem = strong_diffusion(&source, &conditions);
    let e = solve(&problem, &f.disc(), LinearSolver::Auto).unwrap_err();
    assert_eq!(e, EllipticError::NoDirichlet { body: 0, bodies: 1 });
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
    let body = vec![Point::<2>::from([0.0, -1.0]); f.cloud.points.len()];
    let problem = LinearElasticity {
        material: MATERIAL,
        body_force: &body,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    solve(&problem, &f.disc(), LinearSolver::Auto).unwrap_err()
}

/// The error for `free` rigid modes left on a cloud of one body in 2D.
fn free_modes_of_one_body(free: usize) -> EllipticError {
    EllipticError::RigidModesFree {
        free,
        modes: 3,
        body: 0,
        bodies: 1,
    }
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
    assert_eq!(e, free_modes_of_one_body(1));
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
    assert_eq!(e, free_modes_of_one_body(1));
}

#[test]
fn elasticity_without_constraints_leaves_all_modes_free() {
    let e = elasticity_error(|_, _| [None, None]);
    assert_eq!(e, free_modes_of_one_body(3));
}

#[test]
fn model_must_fit_the_dimension() {
    let f = fitted_box::<3>(0.34, 3, GradientKind::Mls, false);
    let conditions =
        vec![VectorCondition::<3>::displacement(Point::<3>::zeros()); f.boundary.len()];
    let body = vec![Point::<3>::zeros(); f.cloud.points.len()];
    let problem = LinearElasticity {
        material: MATERIAL,
        body_force: &body,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let e = solve(&problem, &f.disc(), LinearSolver::Auto).unwrap_err();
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
    let source = vec![1.0; f.cloud.points.len()];
    let problem = strong_diffusion(&source, &conditions);
    let e = solve(&problem, &f.disc(), LinearSolver::Auto).unwrap_err();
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
    let source = vec![0.0; f.cloud.points.len()];
    let problem = strong_diffusion(&source, &conditions);
    let e = solve(&problem, &f.disc(), LinearSolver::Auto).unwrap_err();
    assert!(
        matches!(e, EllipticError::ConflictingDirichlet { first: 0, .. }),
        "{e}"
    );
}

#[test]
fn bad_parameters_are_rejected() {
    let f = fitted_box::<2>(0.2, 6, GradientKind::Mls, false);
    let conditions = vec![ScalarCondition::Dirichlet(0.0); f.boundary.len()];
    let source = vec![0.0; f.cloud.points.len()];
    let mut problem = Diffusion {
        conductivity: -1.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    assert!(matches!(
        solve(&problem, &f.disc(), LinearSolver::Auto),
        Err(EllipticError::InvalidParameter { .. })
    ));
    problem.conductivity = 1.0;
    problem.dirichlet = DirichletMethod::Nitsche { penalty: 0.0 };
    assert!(matches!(
        solve(&problem, &f.disc(), LinearSolver::Auto),
        Err(EllipticError::InvalidParameter { .. })
    ));
    problem.dirichlet = DirichletMethod::Strong;
    let short = &source[1..];
    problem.source = short;
    assert!(matches!(
        solve(&problem, &f.disc(), LinearSolver::Auto),
        Err(EllipticError::LengthMismatch { what: "source", .. })
    ));
}

/// Two boxes side by side (`x ∈ [0, 1]` and `[2, 3]`) make two bodies and a block-diagonal `K`:
/// conditions that hold the first box only leave the second free, and the error names it.
#[test]
fn every_body_needs_its_own_dirichlet_conditions() {
    let f = common::fitted_boxes::<2>(0.2, 1, GradientKind::Mls, true, 2);
    let source = vec![1.0; f.cloud.points.len()];
    let body_force = vec![Point::<2>::from([0.0, -1.0]); f.cloud.points.len()];
    let on_left_edge =
        |x: &Point<2>, of_both: bool| x[0] < 1e-9 || (of_both && x[0] < 2.0 + 1e-9 && x[0] > 1.5);
    for of_both in [false, true] {
        let scalar: Vec<ScalarCondition> = f
            .boundary
            .position
            .iter()
            .map(|x| {
                if on_left_edge(x, of_both) {
                    ScalarCondition::Dirichlet(0.0)
                } else {
                    ScalarCondition::Neumann(0.0)
                }
            })
            .collect();
        let diffusion = Diffusion {
            conductivity: 1.0,
            source: &source,
            conditions: &scalar,
            dirichlet: DirichletMethod::Strong,
        };
        let vector: Vec<VectorCondition<2>> = f
            .boundary
            .position
            .iter()
            .map(|x| VectorCondition {
                fixed: if on_left_edge(x, of_both) {
                    [Some(0.0), Some(0.0)]
                } else {
                    [None, None]
                },
                traction: Point::<2>::zeros(),
            })
            .collect();
        let elasticity = LinearElasticity {
            material: MATERIAL,
            body_force: &body_force,
            conditions: &vector,
            dirichlet: DirichletMethod::Strong,
        };
        let scalar_result = solve(&diffusion, &f.disc(), LinearSolver::Auto);
        let vector_result = solve(&elasticity, &f.disc(), LinearSolver::Auto);
        if of_both {
            // The two bodies carry the same load with the same support: the same solution.
            let u = scalar_result.unwrap().u;
            let w: Vec<f64> = vector_result
                .unwrap()
                .u
                .iter()
                .flat_map(|d| [d[0], d[1]])
                .collect();
            for (field, per_node) in [(&u, 1), (&w, 2)] {
                let half = field.len() / 2;
                let gap = (0..half)
                    .map(|k| (field[k] - field[half + k]).abs())
                    .fold(0.0, f64::max);
                let scale = field.iter().map(|v| v.abs()).fold(0.0, f64::max);
                assert!(
                    scale > 0.0 && gap <= 1e-8 * scale,
                    "{per_node} per node: {gap:e} of {scale:e}"
                );
            }
        } else {
            let e = scalar_result.unwrap_err();
            assert_eq!(e, EllipticError::NoDirichlet { body: 1, bodies: 2 });
            assert!(e.to_string().contains("on body 1 of 2"), "{e}");
            let e = vector_result.unwrap_err();
            assert_eq!(
                e,
                EllipticError::RigidModesFree {
                    free: 3,
                    modes: 3,
                    body: 1,
                    bodies: 2
                }
            );
            assert!(e.to_string().contains("on body 1 of 2"), "{e}");
        }
    }
}
