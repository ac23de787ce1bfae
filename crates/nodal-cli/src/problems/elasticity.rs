//! `problem = "elasticity"`: small-strain linear elasticity with nodal integration
//! (`docs/theory.md` §1, §4): displacement, stress, von Mises, strain energy, reactions, the stress
//! concentration on a region, the stress-intensity factor of a crack tip, and errors against
//! `elasticity.exact` when it is given.

use nalgebra::SMatrix;
use nodal_core::expression::Expression;
use nodal_core::geometry::Shape;
use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_core::Point;
use nodal_elliptic::norms::{max_relative_vector, relative_h1_seminorm_vector, relative_l2_vector};
use nodal_elliptic::{
    largest_principal_stress, voigt_pairs, BoundarySamples, DirichletMethod, Elasticity,
    ElasticitySolution, LinearElasticity, Material, VectorCondition,
};

use super::operators::{discretisation_fields, discretisation_metrics};
use super::statics::{
    coordinates, dirichlet_method, solve, solve_metrics, stage_timings, StaticRun, REGION_TOLERANCE,
};
use super::Evaluation;
use crate::case::schema::{ConditionKind, ElasticityModel};
use crate::case::settings_solve::{Condition, ElasticitySettings, StaticSettings, Value};
use crate::io::summary::Metrics;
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

/// The samples of `samples` inside `region` (`φ_region(x_b) ≤ REGION_TOLERANCE h`).
fn samples_in<const D: usize>(
    samples: &BoundarySamples<D>,
    region: &Shape<D>,
    spacing: f64,
) -> Vec<usize> {
    (0..samples.len())
        .filter(|&b| region.distance(&samples.position[b]) <= REGION_TOLERANCE * spacing)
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

/// The condition of every boundary sample from the case's conditions that hold it
/// (`assigned`): per component, the first displacement that fixes it, else the first traction
/// or stress; `"exact"` values from `exact` (displacement, or its traction `σ(u*) n_b`).
fn sample_conditions<const D: usize>(
    statics: &StaticSettings,
    material: &Material,
    exact: Option<&[Expression]>,
    samples: &BoundarySamples<D>,
    assigned: &[Vec<usize>],
) -> Vec<VectorCondition<D>> {
    assigned
        .iter()
        .enumerate()
        .map(|(b, held)| {
            let x = &samples.position[b];
            let (u_exact, traction_exact) = match exact {
                Some(e) => {
                    let (u, g) = exact_at(e, x);
                    (u, material.stress_of_gradient(&g) * samples.normal[b])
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
        .collect()
}

/// `reaction_<region>_<axis>` of every displacement condition: the residual on its eliminated
/// values, so strong Dirichlet only.
fn insert_reactions<const D: usize>(
    metrics: &mut Metrics,
    statics: &StaticSettings,
    samples: &BoundarySamples<D>,
    assigned: &[Vec<usize>],
    solution: &ElasticitySolution<D>,
) {
    for (k, c) in statics.conditions.iter().enumerate() {
        if c.kind != ConditionKind::Displacement {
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
}

/// `max σ₁` on `region` over `nominal`: the stress recovered at the boundary samples in the
/// region ([`ElasticitySolution::boundary_stress`]), or at its nodes (`flags`) if it holds no
/// sample.
fn stress_concentration<const D: usize>(
    disc: &nodal_elliptic::Discretisation<'_, D>,
    solution: &ElasticitySolution<D>,
    region: &Shape<D>,
    flags: &[u8],
    nominal: f64,
) -> f64 {
    let inside = samples_in(disc.boundary, region, disc.spacing);
    let recovered = solution.boundary_stress(disc, &inside);
    let largest = if recovered.is_empty() {
        (0..disc.node_count())
            .filter(|&i| flags[i] > 0)
            .map(|i| largest_principal_stress(&solution.stress[i]))
            .fold(f64::NEG_INFINITY, f64::max)
    } else {
        recovered
            .iter()
            .map(largest_principal_stress)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    largest / nominal
}

/// The entry `name` of a list of named regions or node flags.
fn named<'a, T>(list: &'a [(String, T)], name: &str) -> &'a T {
    &list
        .iter()
        .find(|(n, _)| n == name)
        .expect("region names are checked by Settings")
        .1
}

/// The errors against `exact` (`error_l2_rel`, `error_h1_rel`, `error_max_rel`) and the fields
/// `displacement_exact`, `error`.
fn insert_errors<const D: usize>(
    metrics: &mut Metrics,
    fields: &mut Vec<Field>,
    exact: &[Expression],
    disc: &nodal_elliptic::Discretisation<'_, D>,
    solution: &ElasticitySolution<D>,
) {
    let (u_exact, g_exact): (Vec<Point<D>>, Vec<SMatrix<f64, D, D>>) =
        disc.points.iter().map(|x| exact_at(exact, x)).unzip();
    metrics.insert(
        "error_l2_rel".into(),
        relative_l2_vector(disc.volumes, &solution.u, &u_exact),
    );
    metrics.insert(
        "error_h1_rel".into(),
        relative_h1_seminorm_vector(disc.volumes, &solution.displacement_gradient, &g_exact),
    );
    metrics.insert(
        "error_max_rel".into(),
        max_relative_vector(&solution.u, &u_exact),
    );
    let error: Vec<Point<D>> = solution
        .u
        .iter()
        .zip(&u_exact)
        .map(|(a, b)| a - b)
        .collect();
    fields.push(Field::vector("displacement_exact", &u_exact));
    fields.push(Field::vector("error", &error));
}

/// `displacement`, the stress components `stress_<r><c>` (`r ≤ c`) and `von_mises`.
fn solution_fields<const D: usize>(fields: &mut Vec<Field>, solution: ElasticitySolution<D>) {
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
}

/// Solves one run.
pub fn evaluate<const D: usize>(
    run: &StaticRun<'_, D>,
    problem: &ElasticitySettings,
    statics: &StaticSettings,
) -> anyhow::Result<Evaluation>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let (cloud, region_nodes) = (run.on.cloud, run.on.region_nodes);
    let material = material(problem);
    let (d, samples, assigned) = run.prepare(&statics.conditions)?;
    let exact = problem.exact.as_deref();
    let conditions = sample_conditions(statics, &material, exact, &samples, &assigned);
    let body_force: Vec<Point<D>> = cloud
        .points
        .iter()
        .map(|x| Point::<D>::from_fn(|k, _| problem.body_force[k].eval(coordinates(x))))
        .collect();
    let disc = nodal_elliptic::Discretisation::from_core(cloud, &d, &samples);
    let dirichlet = dirichlet_method(&statics.solver, &d, &samples);
    let elasticity = LinearElasticity {
        material,
        body_force: &body_force,
        conditions: &conditions,
        dirichlet,
    };
    let Some(solution) = solve(run, &elasticity, &disc, &statics.solver)? else {
        return Ok(Evaluation::checked());
    };
    let mut metrics = discretisation_metrics(cloud, &d);
    solve_metrics(&mut metrics, &solution.report);
    metrics.insert("strain_energy".into(), solution.energy);
    metrics.insert("boundary_samples".into(), samples.len() as f64);
    metrics.insert(
        "von_mises_max".into(),
        solution.von_mises.iter().copied().fold(0.0, f64::max),
    );
    if dirichlet == DirichletMethod::Strong {
        insert_reactions(&mut metrics, statics, &samples, &assigned, &solution);
    }
    if let Some((region, nominal)) = &problem.concentration {
        let (shape, flags) = (named(run.regions, region), named(region_nodes, region));
        let concentration = stress_concentration(&disc, &solution, shape, flags, *nominal);
        metrics.insert("stress_concentration".into(), concentration);
    }
    if let Some(sif) = &problem.sif {
        super::fracture::insert_sif_metrics(&mut metrics, sif, &material, &disc, &solution)?;
    }
    let mut fields = discretisation_fields(cloud, &d);
    if let Some(e) = exact {
        insert_errors(&mut metrics, &mut fields, e, &disc, &solution);
    }
    let timings = stage_timings(&d, &solution.report);
    let pairs = d.neighbours.pair_count();
    solution_fields(&mut fields, solution);
    Ok(Evaluation {
        metrics,
        fields,
        timings,
        pairs,
    })
}
