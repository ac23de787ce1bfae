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
    forces.evaluate(
        body,
        m,
        &body.hourglass_stiffness(&m.hourglass_moduli(0.1)),
        None,
        x,
    );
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
        forces.evaluate(
            &body,
            &m,
            &body.hourglass_stiffness(&m.hourglass_moduli(0.1)),
            None,
            &x,
        );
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
            &body.hourglass_stiffness(&materials.hourglass_moduli(0.1)),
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

/// The hourglass energy `½ G_i Σ_j w_ij |r_ij|²` of each particle at positions `x` (the stored
/// energy with the control less that without it).
fn hourglass_energies(body: &nodal_dynamics::Body<2>, x: &[Point<2>]) -> Vec<f64> {
    let m = Materials::uniform(material(MaterialModel::NeoHookean), body.len());
    let mut forces = Forces::new(body);
    forces.evaluate(
        body,
        &m,
        &body.hourglass_stiffness(&m.hourglass_moduli(0.0)),
        None,
        x,
    );
    let elastic = forces.energy.clone();
    forces.evaluate(
        body,
        &m,
        &body.hourglass_stiffness(&m.hourglass_moduli(1.0)),
        None,
        x,
    );
    forces
        .energy
        .iter()
        .zip(&elastic)
        .map(|(e, e0)| e - e0)
        .collect()
}

/// The pair misfit `r_ij = Δx − ½ (F_i + F_j) ΔX` is exact on quadratic motions wherever the
/// gradient is (symmetric stencils, two supports from the boundary of a lattice), so the control
/// leaves the curvature of a smooth flow alone there, while an alternating pattern, which no `F_i`
/// sees, is charged. (The one-sided `Δx − F_i ΔX` would charge the curvature `½ ΔX·∇F·ΔX`.)
#[test]
fn the_hourglass_control_charges_the_modes_and_not_the_curvature_of_a_smooth_motion() {
    let h = 0.1;
    let (body, _) = box_body::<2>(
        Point::<2>::new(2.0, 2.0),
        h,
        0.0,
        false,
        &material(MaterialModel::NeoHookean),
    );
    let reach = 2.0 * 2.6 * h + 1e-9;
    let interior: Vec<usize> = (0..body.len())
        .filter(|&i| {
            body.reference[i]
                .iter()
                .all(|&c| c > reach && c < 2.0 - reach)
        })
        .collect();
    assert!(
        interior.len() >= 16,
        "{} interior particles",
        interior.len()
    );
    let quadratic: Vec<Point<2>> = body
        .reference
        .iter()
        .map(|p| p + Point::<2>::new(0.1 * p[0] * p[0] + 0.05 * p[0] * p[1], -0.08 * p[1] * p[1]))
        .collect();
    let smooth = hourglass_energies(&body, &quadratic);
    let mode: Vec<Point<2>> = body
        .reference
        .iter()
        .map(|p| {
            let parity = ((p[0] / h).round() as i64 + (p[1] / h).round() as i64) % 2;
            p + Point::<2>::new(0.0, if parity == 0 { 1e-3 } else { -1e-3 })
        })
        .collect();
    let charged = hourglass_energies(&body, &mode);
    let largest = |e: &[f64]| interior.iter().map(|&i| e[i].abs()).fold(0.0, f64::max);
    let smallest = interior
        .iter()
        .map(|&i| charged[i])
        .fold(f64::INFINITY, f64::min);
    // The quadratic motion moves the particles by about 0.1 h and the mode by 0.01 h, yet its
    // hourglass energy is round-off beside the mode's.
    assert!(smallest > 0.0, "the mode is not charged");
    assert!(
        largest(&smooth) < 1e-9 * smallest,
        "{} against {smallest}",
        largest(&smooth)
    );
}
