//! What the static problems share, as translation of the case into `nodal-elliptic`: the
//! operators and boundary samples of the case, the condition of each sample from the regions,
//! expression evaluation at points, the solver options and errors, the solve's figures.

use nodal_core::discretise::{Discretisation, DiscretisationSpec};
use nodal_core::expression::Expression;
use nodal_core::geometry::Shape;
use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_core::Point;
use nodal_elliptic::{
    BoundarySamples, DirichletMethod, LinearSolver, SolverOptions, StaticProblem,
};

use super::RunCloud;
use crate::case::schema::{DirichletName, SolverName};
use crate::case::settings_solve::{Condition, SolverSettings};
use crate::error::InputError;
use crate::io::summary::Metrics;

/// Distance over `h` within which a boundary sample belongs to a region (`φ_region(x_b) ≤ tol`):
/// embedded samples lie on `∂Ω` to the root-finding tolerance, not exactly.
pub const REGION_TOLERANCE: f64 = 1e-6;

/// For each sample, the indices of the conditions whose region holds it, in the order of the
/// case (empty: natural). A condition that holds no sample is an error naming it: its region
/// misses the boundary.
pub fn assign_conditions<const D: usize>(
    samples: &BoundarySamples<D>,
    conditions: &[Condition],
    regions: &[(String, Shape<D>)],
    spacing: f64,
) -> Result<Vec<Vec<usize>>, InputError> {
    let tolerance = REGION_TOLERANCE * spacing;
    let shapes: Vec<Option<&Shape<D>>> = conditions
        .iter()
        .map(|c| {
            c.region.as_ref().map(|name| {
                &regions
                    .iter()
                    .find(|(n, _)| n == name)
                    .expect("region names are checked by Settings")
                    .1
            })
        })
        .collect();
    let assigned: Vec<Vec<usize>> = samples
        .position
        .iter()
        .map(|x| {
            (0..shapes.len())
                .filter(|&k| shapes[k].is_none_or(|shape| shape.distance(x) <= tolerance))
                .collect()
        })
        .collect();
    for (k, c) in conditions.iter().enumerate() {
        if !assigned.iter().any(|a| a.contains(&k)) {
            return Err(InputError::key(
                &format!("boundary_conditions[{k}].region"),
                format!(
                    "{:?} holds no boundary sample at spacing {spacing} (does the region reach the boundary of the domain?)",
                    c.region.as_deref().unwrap_or("all")
                ),
            ));
        }
    }
    Ok(assigned)
}

/// `(x, y, z, t)` of a point of `R^D` at `t = 0`.
pub fn coordinates<const D: usize>(x: &Point<D>) -> [f64; 4] {
    let mut c = [0.0; 4];
    c[..D].copy_from_slice(x.as_slice());
    c
}

/// `e(x_i)` at every point.
pub fn evaluate_at<const D: usize>(e: &Expression, points: &[Point<D>]) -> Vec<f64> {
    points.iter().map(|x| e.eval(coordinates(x))).collect()
}

/// `∇e(x)` in `R^D`.
pub fn gradient_at<const D: usize>(e: &Expression, x: &Point<D>) -> Point<D> {
    let g = e.eval_jet(coordinates(x)).gradient;
    Point::<D>::from_fn(|k, _| g[k])
}

/// The solver of `settings`.
pub fn linear_solver(settings: &SolverSettings) -> LinearSolver {
    match settings.method {
        SolverName::Auto => LinearSolver::Auto,
        SolverName::Cholesky => LinearSolver::Cholesky,
        SolverName::Lu => LinearSolver::Lu,
        SolverName::Cg => LinearSolver::ConjugateGradient {
            tolerance: settings.tolerance,
            max_iterations: settings.max_iterations,
        },
    }
}

/// The Dirichlet method of `settings`: as asked, or the one that suits the samples
/// ([`DirichletMethod::default_for`]: strong on fitted clouds, Nitsche otherwise).
pub fn dirichlet_method<const D: usize>(
    settings: &SolverSettings,
    discretisation: &Discretisation<D>,
    samples: &BoundarySamples<D>,
) -> DirichletMethod {
    let penalty = settings.penalty;
    match settings.dirichlet {
        Some(DirichletName::Strong) => DirichletMethod::Strong,
        Some(DirichletName::Nitsche) => DirichletMethod::Nitsche { penalty },
        None => DirichletMethod::default_for(discretisation, samples, penalty),
    }
}

/// The solve's figures: `residual_rel`, `solve_seconds`, `unknowns`, `matrix_nonzeros`,
/// `solver_iterations` (CG).
pub fn solve_metrics(metrics: &mut Metrics, report: &nodal_elliptic::SolveReport) {
    metrics.insert("residual_rel".into(), report.residual_rel);
    metrics.insert("solve_seconds".into(), report.seconds);
    metrics.insert("unknowns".into(), report.unknowns as f64);
    metrics.insert("matrix_nonzeros".into(), report.nonzeros as f64);
    if let Some(n) = report.iterations {
        metrics.insert("solver_iterations".into(), n as f64);
    }
}

/// A solver error as the user sees it: ill-posed conditions and strong Dirichlet values on an
/// embedded cloud are faults of the case (`boundary_conditions`, `solver.dirichlet`: exit
/// status 2); anything else is a failure of the run.
pub fn solve_error(e: nodal_elliptic::EllipticError) -> anyhow::Error {
    use nodal_elliptic::EllipticError as E;
    match e {
        E::NoDirichlet { .. } | E::RigidModesFree { .. } | E::ConflictingDirichlet { .. } => {
            InputError::key("boundary_conditions", e).into()
        }
        E::StrongDirichletOffNode { .. } => InputError::key(
            "solver.dirichlet",
            format!("{e}; use \"nitsche\" on clouds without boundary nodes"),
        )
        .into(),
        E::FactorTooLarge { method, source } => InputError::key(
            "solver.method",
            format!(
                "the sparse {method} factor of K needs {}, more than the {} allowed \
                 (--max-memory, or the memory available when the run started): use \
                 method = \"cg\" (no factor), a larger spacing, or raise --max-memory",
                crate::error::bytes(source.needed as f64),
                crate::error::bytes(source.limit as f64)
            ),
        )
        .into(),
        other => anyhow::Error::new(other).context("solve"),
    }
}

/// Solves `problem` on `disc` with the solver of `settings` ([`nodal_elliptic::solve`]), its
/// errors as the user sees them ([`solve_error`]); for `nodal check` (`run.check_only`) only
/// checks it ([`StaticProblem::check`]) and gives `None`.
pub fn solve<const D: usize, P: StaticProblem<D>>(
    run: &StaticRun<'_, D>,
    problem: &P,
    disc: &nodal_elliptic::Discretisation<'_, D>,
    settings: &SolverSettings,
) -> anyhow::Result<Option<P::Solution>> {
    if run.check_only {
        return problem.check(disc).map(|()| None).map_err(solve_error);
    }
    let solver = SolverOptions {
        method: linear_solver(settings),
        factor_memory: run.operators.factor_memory,
    };
    nodal_elliptic::solve(problem, disc, solver)
        .map(Some)
        .map_err(solve_error)
}

/// One static run's input: its cloud, the regions of the case as shapes and the operators.
pub struct StaticRun<'a, const D: usize> {
    /// The cloud and what its operators are built from.
    pub on: RunCloud<'a, D>,
    /// The regions of the case, as shapes.
    pub regions: &'a [(String, Shape<D>)],
    /// The operators of the case.
    pub operators: DiscretisationSpec,
    /// `nodal check`: build the operators and check the problem, solve nothing.
    pub check_only: bool,
}

impl<const D: usize> StaticRun<'_, D>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    /// The start of every static run: the operators on the cloud, its boundary samples, and
    /// for each sample the `conditions` that hold it ([`assign_conditions`]).
    pub fn prepare(
        &self,
        conditions: &[Condition],
    ) -> anyhow::Result<(Discretisation<D>, BoundarySamples<D>, Vec<Vec<usize>>)> {
        let RunCloud {
            cloud,
            kernel,
            domain,
            ..
        } = self.on;
        let d = self.on.discretise(&self.operators)?;
        let samples = BoundarySamples::from_core(cloud, &d, kernel, domain, &self.operators)
            .map_err(samples_error)?;
        let assigned = assign_conditions(&samples, conditions, self.regions, cloud.spacing)?;
        Ok((d, samples, assigned))
    }
}

/// A failure of the boundary samples: a domain without the boundary quadrature that
/// `"integrated"` volumes need is a fault of the case (`operators.volumes`, exit status 2).
fn samples_error(e: nodal_elliptic::EllipticError) -> anyhow::Error {
    match e {
        nodal_elliptic::EllipticError::NoBoundaryQuadrature => InputError::key(
            "operators.volumes",
            "\"integrated\" volumes integrate the boundary data on a quadrature of ∂Ω, which this domain does not have: use a box, or a disk in 2D",
        )
        .into(),
        other => anyhow::Error::new(other),
    }
}

/// The stages of the discretisation, then `assembly` and `solve`.
pub fn stage_timings<const D: usize>(
    d: &Discretisation<D>,
    report: &nodal_elliptic::SolveReport,
) -> Vec<(String, f64)> {
    d.timings
        .iter()
        .map(|(stage, t)| (stage.to_string(), *t))
        .chain([
            ("assembly".to_string(), report.assembly_seconds),
            ("solve".to_string(), report.seconds),
        ])
        .collect()
}
