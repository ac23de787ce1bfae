//! Scalar diffusion `−∇·(k∇u) = s` with nodal integration.

use nalgebra::DMatrix;
use nodal_core::Point;
use rayon::prelude::*;

use crate::assembly::{assemble, LocalBuilder, LocalForm};
use crate::dirichlet::Constraints;
use crate::{DirichletMethod, Discretisation, EllipticError, LinearSystem, Pattern, SolveReport};

/// The boundary condition at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScalarCondition {
    /// No term (homogeneous Neumann).
    Natural,
    /// `u(x_b) = g`.
    Dirichlet(f64),
    /// Flux density `g = k ∂u/∂n` at `x_b`: load `s_b g v_b`.
    Neumann(f64),
}

/// `−∇·(k∇u) = s` in `Ω` with a condition per boundary sample. Weak form with nodal
/// integration (`docs/theory.md` §1): find `u` with, for all `v`,
/// `Σ_i V_i k ∇_i u·∇_i v = Σ_i V_i s_i v_i + Σ_{b ∈ Neumann} s_b g_b v_b`, i.e.
/// `K = Σ_i V_i k G_iᵀ G_i` (`G_i` the gradient row of node `i`: `A_ii = −Σ_j a_ij` on `i`, `a_ij`
/// on `j`), with `v_b = v_i + ∇_i v·(x_b − x_i)`.
///
/// Dirichlet samples are imposed by [`DirichletMethod`]: strongly, or by symmetric Nitsche,
/// adding `−Σ_b s_b [(k n_b·∇_i u) v_b + (k n_b·∇_i v) u_b] + Σ_b s_b (β k/h_i) u_b v_b` to `K`
/// and `−Σ_b s_b (k n_b·∇_i v) g_b + Σ_b s_b (β k/h_i) g_b v_b` to `f` (`i = i(b)`, `h_i` its
/// spacing, [`Discretisation::spacing_at`](crate::Discretisation::spacing_at)).
#[derive(Clone, Copy, Debug)]
pub struct Diffusion<'a> {
    /// `k > 0`.
    pub conductivity: f64,
    /// `s_i` per node.
    pub source: &'a [f64],
    /// One condition per boundary sample.
    pub conditions: &'a [ScalarCondition],
    /// How Dirichlet samples are imposed.
    pub dirichlet: DirichletMethod,
}

/// A solved diffusion problem.
#[derive(Clone, Debug)]
pub struct DiffusionSolution<const D: usize> {
    /// `u_i`.
    pub u: Vec<f64>,
    /// `∇_i u` by the discretisation's gradient.
    pub gradient: Vec<Point<D>>,
    /// `½ uᵀ K u` with the assembled `K` (Nitsche terms included if used).
    pub energy: f64,
    /// `K u − f` per node (non-zero on strongly constrained nodes: their reactions).
    pub residual: Vec<f64>,
    /// Strongly constrained nodes, ascending.
    pub constrained: Vec<usize>,
    /// The solve.
    pub report: SolveReport,
}

impl<const D: usize> DiffusionSolution<D> {
    /// Builds the solution and its post-processing from the solved system.
    pub fn new(
        disc: &Discretisation<'_, D>,
        system: &LinearSystem,
        u: Vec<f64>,
        report: SolveReport,
    ) -> Self {
        let (energy, residual, constrained) = system.post_process(&u);
        Self {
            gradient: disc.gradient.apply(disc.neighbours, &u),
            u,
            energy,
            residual,
            constrained,
            report,
        }
    }

    /// The reaction flux `Σ (K u − f)_i` over the strongly constrained nodes among `nodes`
    /// (the discrete `−∫ k ∂u/∂n dS` the constraint exerts, plus its share of the source).
    pub fn reaction(&self, nodes: &[usize]) -> f64 {
        nodes
            .iter()
            .filter(|i| self.constrained.binary_search(i).is_ok())
            .map(|&i| self.residual[i])
            .sum()
    }
}

impl Diffusion<'_> {
    /// Checks the inputs against `disc` and that every body holds a Dirichlet condition (what
    /// [`Diffusion::assemble`] checks first), without assembling.
    ///
    /// # Errors
    /// Inconsistent inputs, a conductivity that is not positive and finite,
    /// [`EllipticError::NoDirichlet`].
    pub fn check<const D: usize>(&self, disc: &Discretisation<'_, D>) -> Result<(), EllipticError> {
        disc.check()?;
        self.dirichlet.check()?;
        if !(self.conductivity.is_finite() && self.conductivity > 0.0) {
            return Err(EllipticError::InvalidParameter {
                what: "conductivity k",
                expected: "positive and finite",
                value: self.conductivity,
            });
        }
        EllipticError::check_lengths([
            ("source", self.source.len(), disc.node_count()),
            ("conditions", self.conditions.len(), disc.boundary.len()),
        ])?;
        let (bodies, body_of) = disc.sample_bodies();
        let mut held = vec![false; bodies];
        for (condition, &body) in self.conditions.iter().zip(&body_of) {
            if matches!(condition, ScalarCondition::Dirichlet(_)) {
                held[body] = true;
            }
        }
        if let Some(body) = held.iter().position(|held| !held) {
            return Err(EllipticError::NoDirichlet { body, bodies });
        }
        Ok(())
    }

    /// Assembles `K`, `f` and the strong constraints on `pattern` (the 2-ring of
    /// `disc.neighbours`).
    ///
    /// # Errors
    /// Inconsistent inputs, [`EllipticError::NoDirichlet`] (ill-posed), and the strong-Dirichlet
    /// errors of [`DirichletMethod::Strong`].
    pub fn assemble<const D: usize>(
        &self,
        disc: &Discretisation<'_, D>,
        pattern: &Pattern,
    ) -> Result<LinearSystem, EllipticError> {
        self.check(disc)?;
        let mut constraints = Constraints::new(disc.node_count(), 1);
        if self.dirichlet == DirichletMethod::Strong {
            for (b, c) in self.conditions.iter().enumerate() {
                if let ScalarCondition::Dirichlet(g) = *c {
                    constraints.fix(disc, b, 0, g)?;
                }
            }
        }
        let (offsets, order) = disc.boundary.by_node(disc.node_count());
        let forms: Vec<LocalForm> = (0..disc.node_count())
            .into_par_iter()
            .map(|i| self.local_form(disc, i, &order[offsets[i]..offsets[i + 1]]))
            .collect();
        let (matrix, rhs) = assemble(disc, pattern, 1, &forms);
        Ok(LinearSystem {
            matrix,
            rhs,
            constraints: constraints.finish(),
        })
    }

    /// The local form of node `i` with its samples `samples`.
    fn local_form<const D: usize>(
        &self,
        disc: &Discretisation<'_, D>,
        i: usize,
        samples: &[usize],
    ) -> LocalForm {
        let k = self.conductivity;
        let g = disc.gradient_row(i);
        let mut form = LocalBuilder::new(g.len());
        let rows = (0..D).map(|d| g.iter().map(|a| a[d]).collect()).collect();
        form.push(rows, DMatrix::identity(D, D) * (disc.volumes[i] * k));
        form.load[0] += disc.volumes[i] * self.source[i];
        for &b in samples {
            let s = disc.boundary.measure[b];
            let e = disc.boundary.value_row(b, &g, disc.points);
            match (self.conditions[b], self.dirichlet) {
                (ScalarCondition::Natural, _)
                | (ScalarCondition::Dirichlet(_), DirichletMethod::Strong) => {}
                (ScalarCondition::Neumann(flux), _) => form.add_load(s * flux, &e),
                (ScalarCondition::Dirichlet(value), DirichletMethod::Nitsche { penalty }) => {
                    let n = disc.boundary.normal[b];
                    let flux: Vec<f64> = g.iter().map(|a| k * n.dot(a)).collect();
                    let gamma = penalty * k / disc.spacing_at(i);
                    form.add_load(s * gamma * value, &e);
                    form.add_load(-s * value, &flux);
                    form.push(
                        vec![e, flux],
                        DMatrix::from_row_slice(2, 2, &[s * gamma, -s, -s, 0.0]),
                    );
                }
            }
        }
        form.finish()
    }
}
