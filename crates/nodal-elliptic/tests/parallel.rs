//! Gather-style assembly: the parallel result equals the serial one bit for bit.

mod common;

use common::{embedded_disk, fitted_box};
use nodal_core::operator::GradientKind;
use nodal_core::Point;
use nodal_elliptic::{
    Diffusion, DirichletMethod, Elasticity, LinearElasticity, LinearSystem, Material, Pattern,
    ScalarCondition, VectorCondition,
};

fn serial<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(f)
}

fn parallel<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap()
        .install(f)
}

fn bits(s: &LinearSystem) -> (Vec<u64>, Vec<u64>) {
    (
        s.matrix.values.iter().map(|v| v.to_bits()).collect(),
        s.rhs.iter().map(|v| v.to_bits()).collect(),
    )
}

#[test]
fn diffusion_assembly_is_thread_count_independent() {
    let f = embedded_disk(0.05, 1, GradientKind::Mls, true);
    let conditions: Vec<ScalarCondition> = (0..f.boundary.len())
        .map(|b| {
            if b % 2 == 0 {
                ScalarCondition::Dirichlet(0.3)
            } else {
                ScalarCondition::Neumann(1.0)
            }
        })
        .collect();
    let source: Vec<f64> = f.cloud.points.iter().map(|x| x[0].sin()).collect();
    let problem = Diffusion {
        conductivity: 2.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Nitsche { penalty: 20.0 },
    };
    let disc = f.disc();
    let run = || {
        let pattern = Pattern::two_ring(disc.neighbours);
        (pattern.clone(), problem.assemble(&disc, &pattern).unwrap())
    };
    let (p1, s1) = serial(run);
    let (p4, s4) = parallel(run);
    assert_eq!(p1, p4);
    assert_eq!(bits(&s1), bits(&s4));
}

#[test]
fn elasticity_assembly_is_thread_count_independent() {
    let f = fitted_box::<2>(0.05, 2, GradientKind::Rsph1, true);
    let conditions: Vec<VectorCondition<2>> = (0..f.boundary.len())
        .map(|b| {
            if f.boundary.position[b][0] < 1e-9 {
                VectorCondition::displacement(Point::<2>::zeros())
            } else {
                VectorCondition::traction(Point::<2>::from([0.0, -1.0]))
            }
        })
        .collect();
    let body = vec![Point::<2>::from([0.1, 0.0]); f.cloud.points.len()];
    let material = Material {
        young: 3.0,
        poisson: 0.2,
        model: Elasticity::PlaneStress,
    };
    let problem = LinearElasticity {
        material,
        body_force: &body,
        conditions: &conditions,
        dirichlet: DirichletMethod::Nitsche { penalty: 20.0 },
    };
    let disc = f.disc();
    let run = || {
        problem
            .assemble(&disc, &Pattern::two_ring(disc.neighbours))
            .unwrap()
    };
    assert_eq!(bits(&serial(run)), bits(&parallel(run)));
}
