//! `problem = "elasticity"`: small-strain linear elasticity with nodal integration
//! (`docs/theory.md` §1, §4): displacement, stress, von Mises, strain energy, reactions, the stress
//! concentration on a region, the stress-intensity factor of a crack tip, and errors against
//! `elasticity.exact` when it is given.

use nalgebra::{DMatrix, SMatrix};
use nodal_core::cloud::{CloudSpec, PointCloud};
use nodal_core::expression::Expression;
use nodal_core::geometry::{Sdf, Shape};
use nodal_core::kernel::Kernel;
use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_core::Point;
use nodal_elliptic::norms::{relative_h1_seminorm_vector, relative_l2_vector};
use nodal_elliptic::{
    voigt_pairs, DirichletMethod, Elasticity, ElasticitySolution, LinearElasticity, Material,
    VectorCondition,
};

use super::operators::{discretisation_fields, discretisation_metrics};
use super::statics::{
    assemble_and_solve, coordinates, dirichlet_method, forms, linear_solver, prepare,
    solve_metrics, stage_timings,
};
use super::Evaluation;
use crate::case::schema::{ConditionKind, ElasticityModel};
use crate::case::settings_solve::{Condition, ElasticitySettings, StaticSettings, Value};
use crate::case::Settings;
use crate::io::vtk::Field;

const AXES: [&str; 3] = ["x", "y", "z"];

/// The exact displacement `u*(x)` and its gradient `(∇u*)_cd = ∂u*_c/∂x_d`.
fn exact_at<const D: usize>(exact: &[Expression], x: &Point<D>) -> (Point<D>, SMatrix<f64, D, D>) {
    let jets: Vec<_> = exact.iter().map(|e| e.eval_jet(coordinates(x))).collect();
    (
        Point::<D>::from_fn(|c, _| jets[c].value),
        SMatrix::<f64, D, D>::from_fn(|c, d| jets[c].gradient[d]),
    )
}

/// `σ = C : sym(∇u)`.
fn stress_of<const D: usize>(
    material: &Material,
    gradient: &SMatrix<f64, D, D>,
) -> SMatrix<f64, D, D> {
    material.stress(&((gradient + gradient.transpose()) * 0.5))
}

/// The largest principal stress `σ₁` (largest eigenvalue of the in-plane or 3D tensor).
fn principal<const D: usize>(stress: &SMatrix<f64, D, D>) -> f64 {
    DMatrix::from_fn(D, D, |r, c| stress[(r, c)])
        .symmetric_eigenvalues()
        .max()
}

/// The stress at the boundary samples inside `region`, recovered by linear extrapolation from
/// their node, `σ_b = σ_i + ∇_i σ·(x_b − x_i)` (`∇_i σ` by the same gradient, applied to each
/// component). On a fitted cloud the samples sit on their nodes and `σ_b = σ_i`; on an embedded
/// cloud this reads the stress on `∂Ω`, where a concentration peaks, rather than `h/2` inside.
fn boundary_stresses<const D: usize>(
    d: &nodal_core::discretise::Discretisation<D>,
    points: &[Point<D>],
    samples: &nodal_elliptic::BoundarySamples<D>,
    stress: &[SMatrix<f64, D, D>],
    region: &Shape<D>,
    spacing: f64,
) -> Vec<SMatrix<f64, D, D>> {
    let inside: Vec<usize> = (0..samples.len())
        .filter(|&b| {
            region.distance(&samples.position[b]) <= super::statics::REGION_TOLERANCE * spacing
        })
        .collect();
    if inside.is_empty() {
        return Vec::new();
    }
    let gradients: Vec<Vec<Point<D>>> = (0..D * D)
        .map(|k| {
            let component: Vec<f64> = stress.iter().map(|s| s[(k / D, k % D)]).collect();
            d.gradient.apply(&d.neighbours, &component)
        })
        .collect();
    inside
        .iter()
        .map(|&b| {
            let i = samples.node[b] as usize;
            let offset = samples.offset(b, points);
            SMatrix::<f64, D, D>::from_fn(|r, c| {
                stress[i][(r, c)] + gradients[r * D + c][i].dot(&offset)
            })
        })
        .collect()
}

/// The stress tensor of a `"stress"` condition at `x`, from its Voigt components
/// ([`voigt_pairs`] order).
fn voigt_tensor<const D: usize>(c: &Condition, x: &Point<D>) -> SMatrix<f64, D, D> {
    let mut stress = SMatrix::<f64, D, D>::zeros();
    for (k, &(r, col)) in voigt_pairs(D).iter().enumerate() {
        let v = c.values[k]
            .expression()
            .expect("stress components are expressions (checked by Settings)")
            .eval(coordinates(x));
        stress[(r, col)] = v;
        stress[(col, r)] = v;
    }
    stress
}

fn material(settings: &ElasticitySettings) -> Material {
    Material {
        young: settings.young,
        poisson: settings.poisson,
        model: match settings.model {
            ElasticityModel::PlaneStrain => Elasticity::PlaneStrain,
            ElasticityModel::PlaneStress => Elasticity::PlaneStress,
            ElasticityModel::ThreeD => Elasticity::ThreeD,
        },
    }
}

/// Solves one run; `region_nodes` are the node flags of each region.
#[allow(clippy::too_many_arguments)]
pub fn evaluate<const D: usize>(
    cloud: &PointCloud<D>,
    spec: Option<&CloudSpec>,
    kernel: &Kernel<D>,
    domain: &dyn Sdf<D>,
    regions: &[(String, Shape<D>)],
    region_nodes: &[(String, Vec<u8>)],
    settings: &Settings,
) -> anyhow::Result<Evaluation>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let statics: &StaticSettings = settings.statics.as_ref().expect("checked by Settings");
    let problem = statics.elasticity.as_ref().expect("checked by Settings");
    let material = material(problem);
    let (d, samples, assigned) = prepare(cloud, spec, kernel, domain, regions, settings)?;
    let exact = problem.exact.as_deref();
    let conditions: Vec<VectorCondition<D>> = assigned
        .iter()
        .enumerate()
        .map(|(b, held)| {
            let x = &samples.position[b];
            let (u_exact, traction_exact) = match exact {
                Some(e) => {
                    let (u, g) = exact_at(e, x);
                    (u, stress_of(&material, &g) * samples.normal[b])
                }
                None => (Point::<D>::zeros(), Point::<D>::zeros()),
            };
            let value = |c: &Condition, k: usize, exact: &Point<D>| match &c.values[k] {
                Value::Expr(e) => Some(e.eval(coordinates(x))),
                Value::Exact => Some(exact[k]),
                Value::Free => None,
            };
            let mut condition = VectorCondition::free();
            let mut traction_set = [false; D];
            // Per component, the first displacement that fixes it, else the first traction.
            for c in held.iter().map(|&k| &statics.conditions[k]) {
                for (k, set) in traction_set.iter_mut().enumerate() {
                    match c.kind {
                        ConditionKind::Displacement if condition.fixed[k].is_none() => {
                            condition.fixed[k] = value(c, k, &u_exact);
                        }
                        ConditionKind::Traction if !*set => {
                            condition.traction[k] = value(c, k, &traction_exact).unwrap_or(0.0);
                            *set = true;
                        }
                        ConditionKind::Stress if !*set => {
                            let stress = voigt_tensor::<D>(c, x);
                            condition.traction[k] = (stress * samples.normal[b])[k];
                            *set = true;
                        }
                        _ => {}
                    }
                }
            }
            condition
        })
        .collect();
    let body_force: Vec<Point<D>> = cloud
        .points
        .iter()
        .map(|x| Point::<D>::from_fn(|k, _| problem.body_force[k].eval(coordinates(x))))
        .collect();
    let disc = forms(cloud, &d, &samples);
    let dirichlet = dirichlet_method(&statics.solver, &d, &samples);
    let elasticity = LinearElasticity {
        material,
        body_force: &body_force,
        conditions: &conditions,
        dirichlet,
    };
    let (solution, assembly_seconds) = assemble_and_solve(
        &d.neighbours,
        |pattern| elasticity.assemble(&disc, pattern),
        linear_solver(&statics.solver),
        |system, u, report| ElasticitySolution::new(&disc, &material, system, u, report),
    )?;
    let mut metrics = discretisation_metrics(cloud, &d);
    solve_metrics(&mut metrics, &solution.report);
    metrics.insert("strain_energy".into(), solution.energy);
    metrics.insert("boundary_samples".into(), samples.len() as f64);
    metrics.insert(
        "von_mises_max".into(),
        solution.von_mises.iter().copied().fold(0.0, f64::max),
    );
    // Reactions are the residual on eliminated values: strong Dirichlet only.
    for (k, c) in statics.conditions.iter().enumerate() {
        if c.kind != ConditionKind::Displacement || dirichlet != DirichletMethod::Strong {
            continue;
        }
        let mut nodes: Vec<usize> = (0..samples.len())
            .filter(|&b| assigned[b].contains(&k))
            .map(|b| samples.node[b] as usize)
            .collect();
        nodes.sort_unstable();
        nodes.dedup();
        let force = solution.reaction(&nodes);
        let name = c.region.as_deref().unwrap_or("all");
        for a in 0..D {
            metrics.insert(format!("reaction_{name}_{}", AXES[a]), force[a]);
        }
    }
    if let Some((region, nominal)) = &problem.concentration {
        let shape = &regions
            .iter()
            .find(|(n, _)| n == region)
            .expect("region names are checked by Settings")
            .1;
        let flags = &region_nodes
            .iter()
            .find(|(n, _)| n == region)
            .expect("region names are checked by Settings")
            .1;
        let recovered = boundary_stresses(
            &d,
            &cloud.points,
            &samples,
            &solution.stress,
            shape,
            cloud.spacing,
        );
        let nodal = (0..cloud.len())
            .filter(|&i| flags[i] > 0)
            .map(|i| solution.stress[i]);
        let largest = if recovered.is_empty() {
            nodal
                .map(|s| principal(&s))
                .fold(f64::NEG_INFINITY, f64::max)
        } else {
            recovered
                .iter()
                .map(principal)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        metrics.insert("stress_concentration".into(), largest / nominal);
    }
    if let Some(sif) = &problem.sif {
        super::fracture::insert_sif_metrics(
            &mut metrics,
            sif,
            &material,
            &cloud.points,
            &d.volumes,
            &solution.displacement_gradient,
            &solution.stress,
        )?;
    }
    let mut fields = discretisation_fields(cloud, &d);
    if let Some(e) = exact {
        let (u_exact, g_exact): (Vec<Point<D>>, Vec<SMatrix<f64, D, D>>) =
            cloud.points.iter().map(|x| exact_at(e, x)).unzip();
        metrics.insert(
            "error_l2_rel".into(),
            relative_l2_vector(&d.volumes, &solution.u, &u_exact),
        );
        metrics.insert(
            "error_h1_rel".into(),
            relative_h1_seminorm_vector(&d.volumes, &solution.displacement_gradient, &g_exact),
        );
        let error: Vec<Point<D>> = solution
            .u
            .iter()
            .zip(&u_exact)
            .map(|(a, b)| a - b)
            .collect();
        let scale = u_exact.iter().fold(0.0_f64, |m, v| m.max(v.norm()));
        let largest = error.iter().fold(0.0_f64, |m, v| m.max(v.norm()));
        metrics.insert("error_max_rel".into(), largest / scale);
        fields.push(Field::vector("displacement_exact", &u_exact));
        fields.push(Field::vector("error", &error));
    }
    fields.push(Field::vector("displacement", &solution.u));
    for r in 0..D {
        for c in r..D {
            let name = format!("stress_{}{}", AXES[r], AXES[c]);
            fields.push(Field::scalar(
                &name,
                solution.stress.iter().map(|s| s[(r, c)]).collect(),
            ));
        }
    }
    fields.push(Field::scalar("von_mises", solution.von_mises));
    let timings = stage_timings(&d, assembly_seconds, &solution.report);
    Ok(Evaluation {
        metrics,
        fields,
        timings,
    })
}
