//! [`solve`]: the one static solve of a [`StaticProblem`] — pattern, assembly, linear solve,
//! post-processing.

use std::time::Instant;

use crate::{
    solve_system, Diffusion, DiffusionSolution, Discretisation, ElasticitySolution, EllipticError,
    LinearElasticity, LinearSystem, Pattern, SolveReport, SolverOptions,
};

/// A static weak form on a [`Discretisation`] in `R^D`: [`Diffusion`] (one dof per node) and
/// [`LinearElasticity`] (`D` per node, dof `(i, c)` at `D i + c`).
pub trait StaticProblem<const D: usize> {
    /// The solved fields and their post-processing.
    type Solution;

    /// Checks the inputs against `disc` and that the conditions make the problem well posed,
    /// without assembling: what [`StaticProblem::assemble`] checks first.
    ///
    /// # Errors
    /// Inconsistent inputs, ill-posed conditions.
    fn check(&self, disc: &Discretisation<'_, D>) -> Result<(), EllipticError>;

    /// Assembles `K = Σ_i L_iᵀ C_i L_i`, `f` and the strong constraints on `pattern` (the
    /// 2-ring of `disc.neighbours`, `docs/theory.md` §1).
    ///
    /// # Errors
    /// Inconsistent inputs, ill-posed conditions, misplaced strong Dirichlet samples.
    fn assemble(
        &self,
        disc: &Discretisation<'_, D>,
        pattern: &Pattern,
    ) -> Result<LinearSystem, EllipticError>;

    /// The solution of the solved `system` from its dofs `u`.
    fn solution(
        &self,
        disc: &Discretisation<'_, D>,
        system: &LinearSystem,
        u: Vec<f64>,
        report: SolveReport,
    ) -> Self::Solution;
}

/// Solves `problem` on `disc`: builds the 2-ring [`Pattern`] of `disc.neighbours`, assembles
/// `K u = f` ([`StaticProblem::assemble`]), imposes the strong values by elimination and solves
/// with `solver` ([`solve_system`]), then post-processes ([`StaticProblem::solution`]). The
/// report's [`assembly_seconds`](SolveReport::assembly_seconds) time the pattern and the
/// assembly, its [`seconds`](SolveReport::seconds) the linear solve.
///
/// # Errors
/// Those of the assembly (inputs, ill-posed conditions, strong Dirichlet off the nodes) and of
/// [`solve_system`] (factorisation, conjugate gradient).
pub fn solve<const D: usize, P: StaticProblem<D> + ?Sized>(
    problem: &P,
    disc: &Discretisation<'_, D>,
    solver: impl Into<SolverOptions>,
) -> Result<P::Solution, EllipticError> {
    let start = Instant::now();
    let pattern = Pattern::two_ring(disc.neighbours);
    let system = problem.assemble(disc, &pattern)?;
    let assembly_seconds = start.elapsed().as_secs_f64();
    let (u, mut report) = solve_system(&system, solver)?;
    report.assembly_seconds = assembly_seconds;
    Ok(problem.solution(disc, &system, u, report))
}

impl<const D: usize> StaticProblem<D> for Diffusion<'_> {
    type Solution = DiffusionSolution<D>;

    fn check(&self, disc: &Discretisation<'_, D>) -> Result<(), EllipticError> {
        Diffusion::check(self, disc)
    }

    fn assemble(
        &self,
        disc: &Discretisation<'_, D>,
        pattern: &Pattern,
    ) -> Result<LinearSystem, EllipticError> {
        Diffusion::assemble(self, disc, pattern)
    }

    fn solution(
        &self,
        disc: &Discretisation<'_, D>,
        system: &LinearSystem,
        u: Vec<f64>,
        report: SolveReport,
    ) -> DiffusionSolution<D> {
        DiffusionSolution::new(disc, system, u, report)
    }
}

impl<const D: usize> StaticProblem<D> for LinearElasticity<'_, D> {
    type Solution = ElasticitySolution<D>;

    fn check(&self, disc: &Discretisation<'_, D>) -> Result<(), EllipticError> {
        LinearElasticity::check(self, disc)
    }

    fn assemble(
        &self,
        disc: &Discretisation<'_, D>,
        pattern: &Pattern,
    ) -> Result<LinearSystem, EllipticError> {
        LinearElasticity::assemble(self, disc, pattern)
    }

    fn solution(
        &self,
        disc: &Discretisation<'_, D>,
        system: &LinearSystem,
        u: Vec<f64>,
        report: SolveReport,
    ) -> ElasticitySolution<D> {
        ElasticitySolution::new(disc, &self.material, system, u, report)
    }
}
