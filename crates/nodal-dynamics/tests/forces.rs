//! The internal forces are the exact negative gradient of the discrete energy, conserve linear
//! and angular momentum, and — with a compatible gradient — a uniform stress exerts no force on
//! interior particles.

mod common;

use common::box_body;
use nodal_core::Point;
use nodal_dynamics::{Forces, Material, MaterialModel, Materials};

fn material(model: MaterialModel) -> Material {
    Material::from_young_poisson(model, 2.0e6, 0.3975, 1000.0)
}

/// A smooth large deformation plus a rough part (hourglass-like) of the reference points.
fn deform<const D: usize>(reference: &[Point<D>]) -> Vec<Point<D>> {
    reference
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let mut y = *x;
            y[0] += 0.1 * (2.0 * x[1]).sin() + 0.05 * x[0] * x[0];
            y[1] += 0.08 * (3.0 * x[0]).cos() * x[1];
            y[D - 1] += 1e-3 * ((i * 7919 % 13) as f64 / 13.0 - 0.5);
            y
        })
        .collect()
}

fn energy<const D: usize>(
    forces: &mut Forces<D>,
    body: &nodal_dynamics::Body<D>,
    m: &Materials,
    x: &[Point<D>],
) -> f64 {
    forces.evaluate(body, m, &m.hourglass_moduli(0.1), None, x);
    forces.total_energy()
}

/// The body of each law alone, and a bimaterial: a soft neo-Hookean left half bonded to a
/// Saint Venant–Kirchhoff right half 50 times stiffer.
fn material_sets<const D: usize>(body: &nodal_dynamics::Body<D>) -> Vec<(String, Materials)> {
    let n = body.len();
    let mut sets: Vec<(String, Materials)> = [
        MaterialModel::LinearElastic,
        MaterialModel::SaintVenantKirchhoff,
        MaterialModel::NeoHookean,
        MaterialModel::Hencky,
    ]
    .into_iter()
    .map(|model| (format!("{model:?}"), Materials::uniform(material(model), n)))
    .collect();
    let stiff =
        Material::from_young_poisson(MaterialModel::SaintVenantKirchhoff, 1e8, 0.25, 8000.0);
    let halves = body
        .reference
        .iter()
        .map(|x| u32::from(x[0] > 0.5))
        .collect();
    sets.push((
        "bimaterial".into(),
        Materials::new(vec![material(MaterialModel::NeoHookean), stiff], halves),
    ));
    sets
}

fn check_gradient<const D: usize>(corrected: bool)
where
    nodal_core::volume::Dim<D>: nodal_core::volume::VoronoiCellsIn<D>,
{
    let h = if D == 2 { 0.1 } else { 0.25 };
    let (body, _) = box_body::<D>(
        Point::<D>::repeat(1.0),
        h,
        0.25,
        corrected,
        &material(MaterialModel::NeoHookean),
    );
    for (model, m) in material_sets(&body) {
        let x = deform(&body.reference);
        let mut forces = Forces::new(&body);
        forces.evaluate(&body, &m, &m.hourglass_moduli(0.1), None, &x);
        let analytic = forces.force.clone();
        let scale = analytic.iter().map(|f| f.norm()).fold(0.0, f64::max);
        let step = 1e-6;
        for node in (0..body.len()).step_by(body.len() / 7) {
            for c in 0..D {
                let mut plus = x.clone();
                let mut minus = x.clone();
                plus[node][c] += step;
                minus[node][c] -= step;
                let derivative = (energy(&mut forces, &body, &m, &plus)
                    - energy(&mut forces, &body, &m, &minus))
                    / (2.0 * step);
                let error = (analytic[node][c] + derivative).abs() / scale;
                assert!(
                    error < 1e-6,
                    "{model:?}, node {node}, component {c}: {error:e}"
                );
            }
        }
        let total: Point<D> = analytic.iter().sum();
        assert!(total.norm() < 1e-10 * scale, "{model:?}: Σ f = {total:?}");
        if D == 2 && model != "LinearElastic" {
            let torque: f64 = x
                .iter()
                .zip(&analytic)
                .map(|(p, f)| p[0] * f[1] - p[1] * f[0])
                .sum();
            assert!(
                torque.abs() < 1e-10 * scale,
                "{model:?}: Σ x × f = {torque:e}"
            );
        }
    }
}

#[test]
fn forces_are_minus_the_energy_gradient_2d() {
    check_gradient::<2>(true);
    check_gradient::<2>(false);
}

#[test]
fn forces_are_minus_the_energy_gradient_3d() {
    check_gradient::<3>(true);
}

/// Under a uniform stretch `x = F₀ X`, `f_k = −S (C_k + Γ_k)`: zero inside when `C = 0`.
#[test]
fn a_uniform_stress_loads_only_the_boundary_when_the_gradient_is_compatible() {
    let stretch = nalgebra::Matrix2::new(1.1, 0.05, 0.0, 0.95);
    for corrected in [true, false] {
        let m = material(MaterialModel::SaintVenantKirchhoff);
        let (body, disc) = box_body::<2>(Point::<2>::repeat(1.0), 0.05, 0.25, corrected, &m);
        let terms = match &disc.boundary {
            nodal_core::discretise::BoundaryModel::Nodes(b) => b.terms.clone(),
            _ => unreachable!("boundary terms at nodes"),
        };
        let x: Vec<_> = body.reference.iter().map(|p| stretch * p).collect();
        let mut forces = Forces::new(&body);
        let materials = Materials::uniform(m, body.len());
        forces.evaluate(
            &body,
            &materials,
            &materials.hourglass_moduli(0.1),
            None,
            &x,
        );
        let stress = m.energy_and_stress(&stretch).1;
        let scale = (stress * terms.iter().map(|g| g.norm()).fold(0.0, f64::max)).norm();
        let interior = (0..body.len())
            .filter(|&k| terms[k].norm() == 0.0)
            .map(|k| forces.force[k].norm())
            .fold(0.0, f64::max)
            / scale;
        let boundary = (0..body.len())
            .map(|k| (forces.force[k] + stress * terms[k]).norm())
            .fold(0.0, f64::max)
            / scale;
        if corrected {
            assert!(
                interior < 1e-10 && boundary < 1e-10,
                "{interior:e} {boundary:e}"
            );
        } else {
            assert!(interior > 1e-2, "uncorrected interior force {interior:e}");
        }
    }
}
