//! Sparse solves of an assembled [`LinearSystem`] with faer: Cholesky, LU, or Jacobi-preconditioned
//! conjugate gradient.

use std::time::Instant;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::Solve;
use faer::matrix_free::conjugate_gradient::{
    conjugate_gradient, conjugate_gradient_scratch, CgError, CgParams,
};
use faer::{Col, Mat, Par};
use nodal_core::cholesky::{FactorTooLarge, SymbolicCholesky};
use rayon::prelude::*;

use crate::{EllipticError, SymmetricMatrix};

/// An assembled problem `K u = f` with strongly imposed values `u_c`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearSystem {
    /// `K` as assembled (Nitsche terms included, no elimination).
    pub matrix: SymmetricMatrix,
    /// `f` as assembled.
    pub rhs: Vec<f64>,
    /// Strongly imposed `(dof, value)`, ascending dof.
    pub constraints: Vec<(usize, f64)>,
}

impl LinearSystem {
    /// The energy `½ uᵀ K u`, the residual `K u − f` per dof (non-zero on the strongly
    /// constrained dofs: their reactions) and those dofs, ascending.
    pub fn post_process(&self, u: &[f64]) -> (f64, Vec<f64>, Vec<usize>) {
        let ku = self.matrix.mul(u);
        let energy = 0.5 * ku.iter().zip(u).map(|(a, b)| a * b).sum::<f64>();
        let residual = ku.iter().zip(&self.rhs).map(|(a, b)| a - b).collect();
        let constrained = self.constraints.iter().map(|&(dof, _)| dof).collect();
        (energy, residual, constrained)
    }
}

/// Which solver to use. The factorisations run with faer's global parallelism
/// (`faer::set_global_parallelism`); a parallel factorisation sums in an order that depends on
/// the thread count, so the `nodal` binary sets it to `Par::Seq` and its results are identical
/// for every `--threads` (the factorisation gained little from 2 threads: 2.4 s against 2.6 s
/// serial at 1e5 nodes in 2D).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum LinearSolver {
    /// Sparse Cholesky, falling back to sparse LU if Cholesky fails (an indefinite `K`, e.g.
    /// Nitsche with too small a penalty); the report says so.
    #[default]
    Auto,
    /// Sparse Cholesky `LLᵀ` (faer; reads the lower triangle).
    Cholesky,
    /// Sparse LU with partial pivoting (faer).
    Lu,
    /// Conjugate gradient with the Jacobi preconditioner `diag(K)⁻¹` (faer `matrix_free`),
    /// from a zero initial guess, stopping at `‖K u − f‖ ≤ tolerance ‖f‖`.
    ConjugateGradient {
        /// Relative residual tolerance.
        tolerance: f64,
        /// Iteration limit.
        max_iterations: usize,
    },
}

/// A solver and the memory its factor may take.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SolverOptions {
    /// The method.
    pub method: LinearSolver,
    /// The most memory, in bytes, a direct solver's factor may take: the Cholesky factor is
    /// analysed before it is computed ([`SymbolicCholesky::factor_bytes`]) and refused beyond
    /// it; an LU factor is estimated as twice the Cholesky factor of the same pattern (`L` and
    /// `U` without pivoting fill). `None`: no limit.
    pub factor_memory: Option<u64>,
}

impl From<LinearSolver> for SolverOptions {
    /// `method` with no memory limit.
    fn from(method: LinearSolver) -> Self {
        Self {
            method,
            factor_memory: None,
        }
    }
}

/// The method that produced a solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverUsed {
    /// Sparse Cholesky.
    Cholesky,
    /// Sparse LU.
    Lu,
    /// Jacobi-preconditioned conjugate gradient.
    ConjugateGradient,
}

/// What a solve did.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveReport {
    /// The method actually used.
    pub method: SolverUsed,
    /// `‖K' u − f'‖ / ‖f'‖` of the system actually solved (constrained rows and columns
    /// eliminated, lifted right-hand side), computed after the solve; `‖K' u − f'‖` if `f' = 0`.
    pub residual_rel: f64,
    /// Wall-clock seconds of the solve (factorisation or iterations, and the residual).
    pub seconds: f64,
    /// Wall-clock seconds of the 2-ring pattern and the assembly of `K`, `f` when
    /// [`solve`](crate::solve) assembled the system; 0 from [`solve_system`] alone.
    pub assembly_seconds: f64,
    /// Iterations (conjugate gradient only).
    pub iterations: Option<usize>,
    /// Number of unknowns.
    pub unknowns: usize,
    /// Stored entries of the matrix (both triangles).
    pub nonzeros: usize,
    /// Why the requested method was not the one used (Auto's fallback), if it was not.
    pub note: Option<String>,
}

/// Solves `K u = f` with the constraints `u_c` imposed by elimination: rows and columns of
/// constrained dofs are replaced by `K_cc` on the diagonal (keeping the scale and the symmetry),
/// `f'_f = f_f − K_fc u_c`, `f'_c = K_cc u_c`.
///
/// # Errors
/// [`EllipticError::FactorTooLarge`] before any factorisation, [`EllipticError::Factorisation`]
/// (Cholesky or LU), [`EllipticError::ConjugateGradient`], [`EllipticError::InvalidParameter`]
/// for a CG tolerance that is not positive.
pub fn solve_system(
    system: &LinearSystem,
    solver: impl Into<SolverOptions>,
) -> Result<(Vec<f64>, SolveReport), EllipticError> {
    let start = Instant::now();
    let SolverOptions {
        method: solver,
        factor_memory,
    } = solver.into();
    let (reduced, rhs) = eliminate(system);
    let direct = || Direct::analyse(&reduced, factor_memory);
    let (u, method, iterations, note) = match solver {
        LinearSolver::Cholesky => {
            let u = direct()?.cholesky(&reduced, &rhs)?;
            (u, SolverUsed::Cholesky, None, None)
        }
        LinearSolver::Lu => (direct()?.lu(&reduced, &rhs)?, SolverUsed::Lu, None, None),
        LinearSolver::Auto => {
            let direct = direct()?;
            match direct.cholesky(&reduced, &rhs) {
                Ok(u) => (u, SolverUsed::Cholesky, None, None),
                Err(e @ EllipticError::FactorTooLarge { .. }) => return Err(e),
                Err(e) => {
                    let note = format!("{e}; solved by LU instead");
                    (direct.lu(&reduced, &rhs)?, SolverUsed::Lu, None, Some(note))
                }
            }
        }
        LinearSolver::ConjugateGradient {
            tolerance,
            max_iterations,
        } => {
            let (u, iterations) = cg(&reduced, &rhs, tolerance, max_iterations)?;
            (u, SolverUsed::ConjugateGradient, Some(iterations), None)
        }
    };
    let residual = reduced.mul(&u);
    let r: f64 = residual
        .iter()
        .zip(&rhs)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt();
    let f = norm(&rhs);
    let report = SolveReport {
        method,
        residual_rel: if f > 0.0 { r / f } else { r },
        seconds: start.elapsed().as_secs_f64(),
        assembly_seconds: 0.0,
        iterations,
        unknowns: rhs.len(),
        nonzeros: reduced.nonzeros(),
        note,
    };
    Ok((u, report))
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The diagonal that replaces a constrained row: `K_cc`, or 1 if that is not positive.
fn pivot(matrix: &SymmetricMatrix, r: usize) -> f64 {
    let d = matrix.diagonal(r);
    if d > 0.0 {
        d
    } else {
        1.0
    }
}

/// `K'` and `f'` of [`solve_system`], one row per task.
fn eliminate(system: &LinearSystem) -> (SymmetricMatrix, Vec<f64>) {
    let k = &system.matrix;
    let n = k.dimension();
    let mut fixed: Vec<Option<f64>> = vec![None; n];
    for &(dof, value) in &system.constraints {
        fixed[dof] = Some(value);
    }
    let mut reduced = k.clone();
    let rhs: Vec<f64> = reduced
        .rows_mut()
        .into_par_iter()
        .enumerate()
        .map(|(r, row)| {
            let (cols, vals) = k.row(r);
            if let Some(value) = fixed[r] {
                let d = pivot(k, r);
                for (out, &c) in row.iter_mut().zip(cols) {
                    *out = if c == r { d } else { 0.0 };
                }
                return d * value;
            }
            let mut f = system.rhs[r];
            for ((out, &c), v) in row.iter_mut().zip(cols).zip(vals) {
                if let Some(value) = fixed[c] {
                    f -= v * value;
                    *out = 0.0;
                }
            }
            f
        })
        .collect();
    (reduced, rhs)
}

fn column(rhs: &[f64]) -> Mat<f64> {
    Mat::from_fn(rhs.len(), 1, |i, _| rhs[i])
}

/// The symbolic Cholesky analysis of `K'` and the memory limit: what the direct solvers check
/// before they allocate a factor.
struct Direct {
    symbolic: SymbolicCholesky,
    factor_memory: Option<u64>,
}

impl Direct {
    fn analyse(
        matrix: &SymmetricMatrix,
        factor_memory: Option<u64>,
    ) -> Result<Self, EllipticError> {
        let symbolic = SymbolicCholesky::analyse(matrix.as_faer()).map_err(|message| {
            EllipticError::Factorisation {
                method: "Cholesky",
                message,
            }
        })?;
        Ok(Self {
            symbolic,
            factor_memory,
        })
    }

    /// `Ok` when `copies` factors of the analysed size fit in the limit.
    fn fits(&self, method: &'static str, copies: u64) -> Result<(), EllipticError> {
        let needed = copies * self.symbolic.factor_bytes();
        match self.factor_memory {
            Some(limit) if needed > limit => Err(EllipticError::FactorTooLarge {
                method,
                source: FactorTooLarge { needed, limit },
            }),
            _ => Ok(()),
        }
    }

    fn cholesky(&self, matrix: &SymmetricMatrix, rhs: &[f64]) -> Result<Vec<f64>, EllipticError> {
        self.fits("Cholesky", 1)?;
        let llt = self.symbolic.factorise(matrix.as_faer()).map_err(|e| {
            EllipticError::Factorisation {
                method: "Cholesky",
                message: format!(
                    "{e} (K is not positive definite: a Nitsche penalty β that is too small, or constraints that leave K singular)"
                ),
            }
        })?;
        Ok(entries(&llt.solve(column(rhs))))
    }

    /// LU, refused when twice the Cholesky factor exceeds the limit.
    fn lu(&self, matrix: &SymmetricMatrix, rhs: &[f64]) -> Result<Vec<f64>, EllipticError> {
        self.fits("LU", 2)?;
        let lu = matrix
            .as_faer()
            .sp_lu()
            .map_err(|e| EllipticError::Factorisation {
                method: "LU",
                message: format!("{e:?} (K is singular)"),
            })?;
        Ok(entries(&lu.solve(column(rhs))))
    }
}

fn entries(x: &Mat<f64>) -> Vec<f64> {
    (0..x.nrows()).map(|i| x[(i, 0)]).collect()
}

/// Jacobi-preconditioned CG from `x = 0` (passed as `MaybeNonZero`: faer 0.24's
/// `InitialGuessStatus::Zero` wrongly reports SPD matrices as indefinite).
fn cg(
    matrix: &SymmetricMatrix,
    rhs: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Result<(Vec<f64>, usize), EllipticError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(EllipticError::InvalidParameter {
            what: "conjugate gradient tolerance",
            expected: "positive and finite",
            value: tolerance,
        });
    }
    let n = rhs.len();
    let inverse_diagonal = Col::from_fn(n, |r| 1.0 / pivot(matrix, r));
    let precond = inverse_diagonal.as_diagonal();
    let op = matrix.as_faer();
    let par = Par::rayon(0);
    let params = CgParams {
        rel_tolerance: tolerance,
        max_iters: max_iterations,
        ..Default::default()
    };
    let mut x = Mat::<f64>::zeros(n, 1);
    let b = column(rhs);
    let mut buffer = MemBuffer::new(conjugate_gradient_scratch(precond, op, 1, par));
    let info = conjugate_gradient(
        x.as_mut(),
        precond,
        op,
        b.as_ref(),
        params,
        |_| {},
        par,
        MemStack::new(&mut buffer),
    )
    .map_err(|e| {
        EllipticError::ConjugateGradient(match e {
            CgError::NoConvergence { rel_residual, .. } => format!(
                "no convergence in {max_iterations} iterations (relative residual {rel_residual:.3e} > {tolerance:.1e})"
            ),
            CgError::NonPositiveDefiniteOperator => {
                "K is not positive definite (a Nitsche penalty β that is too small?)".into()
            }
            CgError::NonPositiveDefinitePreconditioner => {
                "the Jacobi preconditioner is not positive definite".into()
            }
        })
    })?;
    Ok(((0..n).map(|i| x[(i, 0)]).collect(), info.iter_count))
}
