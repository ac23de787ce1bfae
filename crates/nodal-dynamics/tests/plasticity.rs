//! J2 plasticity inside a body: under a homogeneous motion `x = F(t) X` every particle of a
//! total-Lagrangian body (corrected RSPH1 reproduces `F` exactly, boundary rows included) follows
//! the return map of a single material point along the same path, and an evaluation that does not
//! advance time (`dt = 0`) leaves the plastic state where it was.

mod common;

use common::box_body;
use nodal_core::Point;
use nodal_dynamics::{
    Formulation, Hardening, Material, MaterialModel, Materials, PlasticState, Tensor,
    TotalLagrangian, J2,
};

/// Copper with linear hardening.
fn copper() -> Material {
    Material::from_young_poisson(MaterialModel::Hencky, 117e9, 0.35, 8930.0).with_plasticity(J2 {
        yield_stress: 400e6,
        hardening: Hardening::Linear { modulus: 100e6 },
    })
}

/// Step `k` of a path of stretch, shear and rotation to a yield well passed.
fn path(k: usize) -> Tensor<3> {
    let s = k as f64 / 20.0;
    let (sin, cos) = (0.6 * s).sin_cos();
    let rotation = Tensor::<3>::new(cos, -sin, 0.0, sin, cos, 0.0, 0.0, 0.0, 1.0);
    rotation
        * Tensor::<3>::new(
            1.0 + 0.05 * s,
            0.04 * s,
            0.0,
            0.0,
            1.0 - 0.02 * s,
            0.0,
            0.0,
            0.0,
            1.0 - 0.02 * s,
        )
}

#[test]
fn a_homogeneous_motion_yields_every_particle_as_one_material_point() {
    let material = copper();
    let (body, _) = box_body(Point::<3>::new(1.0, 0.5, 0.5), 0.125, 0.0, true, &material);
    let n = body.len();
    let reference = body.reference.clone();
    let mut tl = TotalLagrangian::new(body, Materials::uniform(material, n), 0.05);
    let velocities = vec![Point::<3>::zeros(); n];
    let mut point = PlasticState::default();
    for k in 1..=20 {
        let f = path(k);
        let x: Vec<Point<3>> = reference.iter().map(|p| f * p).collect();
        tl.evaluate(&x, &velocities, 1e-6);
        let (_, stress, state) = material.respond(&f, &point);
        point = state;
        let states = tl.plastic_states().unwrap();
        for (i, s) in states.iter().enumerate() {
            assert!(
                (s.plastic_strain - point.plastic_strain).abs() < 1e-9,
                "step {k}, particle {i}: ε̄ᵖ {} against {}",
                s.plastic_strain,
                point.plastic_strain
            );
        }
        let worst = tl
            .deformation()
            .iter()
            .map(|fi| (material.elastic_stress(fi, &states[0]) - stress).norm())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6 * stress.norm(), "step {k}: |ΔP| = {worst}");
        // Evaluating again without advancing time returns from the same committed state.
        let before = states.to_vec();
        tl.evaluate(&x, &velocities, 0.0);
        assert_eq!(tl.plastic_states().unwrap(), &before[..], "step {k}");
    }
    assert!(point.plastic_strain > 0.02, "{}", point.plastic_strain);
}
