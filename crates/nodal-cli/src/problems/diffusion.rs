//! `problem = "diffusion"`: `−∇·(k∇u) = s` solved with nodal integration on the operators of
//! the case (`docs/theory.md` §1, §4), errors against `diffusion.exact` when it is given.

use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_core::Point;
use nodal_elliptic::norms::{max_relative, relative_h1_seminorm, relative_l2};
use nodal_elliptic::{Diffusion, ScalarCondition};

use super::operators::{discretisation_fields, discretisation_metrics};
use super::statics::{
    dirichlet_method, evaluate_at, gradient_at, solve, solve_metrics, stage_timings, StaticRun,
};
use super::Evaluation;
use crate::case::schema::ConditionKind;
use crate::case::settings_solve::{DiffusionSettings, StaticSettings, Value};
use crate::io::vtk::Field;

/// Solves one run.
pub fn evaluate<const D: usize>(
    run: &StaticRun<'_, D>,
    problem: &DiffusionSettings,
    statics: &StaticSettings,
) -> anyhow::Result<Evaluation>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let cloud = run.on.cloud;
    let k = problem.conductivity;
    let (d, samples, assigned) = run.prepare(&statics.conditions)?;
    let exact = problem.exact.as_ref();
    let conditions: Vec<ScalarCondition> = assigned
        .iter()
        .enumerate()
        .map(|(b, c)| {
            let Some(c) = c.first().map(|&c| &statics.conditions[c]) else {
                return ScalarCondition::Natural;
            };
            let x = &samples.position[b];
            let value = match (&c.values[0], c.kind) {
                (Value::Expr(e), _) => evaluate_at(e, std::slice::from_ref(x))[0],
                (Value::Exact, ConditionKind::Dirichlet) => {
                    let e = exact.expect("checked by Settings");
                    evaluate_at(e, std::slice::from_ref(x))[0]
                }
                (Value::Exact, _) => {
                    let e = exact.expect("checked by Settings");
                    k * gradient_at(e, x).dot(&samples.normal[b])
                }
                (Value::Free, _) => unreachable!("rejected by Settings"),
            };
            match c.kind {
                ConditionKind::Dirichlet => ScalarCondition::Dirichlet(value),
                _ => ScalarCondition::Neumann(value),
            }
        })
        .collect();
    let source = evaluate_at(&problem.source, &cloud.points);
    let disc = nodal_elliptic::Discretisation::from_core(cloud, &d, &samples);
    let diffusion = Diffusion {
        conductivity: k,
        source: &source,
        conditions: &conditions,
        dirichlet: dirichlet_method(&statics.solver, &d, &samples),
    };
    let Some(solution) = solve(run, &diffusion, &disc, &statics.solver)? else {
        return Ok(Evaluation::checked());
    };
    let mut metrics = discretisation_metrics(cloud, &d);
    solve_metrics(&mut metrics, &solution.report);
    metrics.insert("energy".into(), solution.energy);
    metrics.insert("boundary_samples".into(), samples.len() as f64);
    let mut fields = discretisation_fields(cloud, &d);
    if let Some(e) = exact {
        let u_exact = evaluate_at(e, &cloud.points);
        let grad_exact: Vec<Point<D>> = cloud.points.iter().map(|x| gradient_at(e, x)).collect();
        metrics.insert(
            "error_l2_rel".into(),
            relative_l2(&d.volumes, &solution.u, &u_exact),
        );
        metrics.insert(
            "error_h1_rel".into(),
            relative_h1_seminorm(&d.volumes, &solution.gradient, &grad_exact),
        );
        metrics.insert("error_max_rel".into(), max_relative(&solution.u, &u_exact));
        let error: Vec<f64> = solution
            .u
            .iter()
            .zip(&u_exact)
            .map(|(a, b)| a - b)
            .collect();
        fields.push(Field::scalar("u_exact", u_exact));
        fields.push(Field::scalar("error", error));
    }
    fields.push(Field::scalar("u", solution.u));
    fields.push(Field::vector("grad_u", &solution.gradient));
    let timings = stage_timings(&d, &solution.report);
    let pairs = d.neighbours.pair_count();
    Ok(Evaluation {
        metrics,
        fields,
        timings,
        pairs,
    })
}
