//! Small-strain linear elasticity with nodal integration.

use nalgebra::{DMatrix, SMatrix};
use nodal_core::Point;
use rayon::prelude::*;

use crate::assembly::{assemble, on_component, LocalBuilder, LocalForm};
use crate::dirichlet::Constraints;
use crate::material::voigt_pairs;
use crate::rigid::free_rigid_modes;
use crate::{
    DirichletMethod, Discretisation, EllipticError, LinearSystem, Material, Pattern, SolveReport,
};

/// The boundary condition at one sample, per component: a prescribed displacement where
/// `fixed[c]` is `Some`, otherwise the traction density `traction[c]` (load `s_b t_c w_{b,c}`;
/// zero for a free surface). One struct rather than an enum because mixed conditions (a roller:
/// `u_x` fixed, `t_y` given) are common.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VectorCondition<const D: usize> {
    /// Prescribed displacement components.
    pub fixed: [Option<f64>; D],
    /// Traction density `t = σn`, used on the components that are not fixed.
    pub traction: Point<D>,
}

impl<const D: usize> VectorCondition<D> {
    /// Traction-free.
    pub fn free() -> Self {
        Self::traction(Point::<D>::zeros())
    }

    /// A prescribed traction density on every component.
    pub fn traction(t: Point<D>) -> Self {
        Self {
            fixed: [None; D],
            traction: t,
        }
    }

    /// A prescribed displacement on every component.
    pub fn displacement(u: Point<D>) -> Self {
        Self {
            fixed: std::array::from_fn(|c| Some(u[c])),
            traction: Point::<D>::zeros(),
        }
    }
}

/// Linear elasticity (`docs/theory.md` §1): `ε_i(u) = sym(Σ_j (u_j − u_i) ⊗ a_ij)`,
/// `K = Σ_i V_i B_iᵀ D B_i` (`B_i` the Voigt strain rows of node `i`, engineering shear,
/// [`voigt_pairs`](crate::voigt_pairs) ordering; `D` from [`Material::voigt_matrix`]), load
/// `Σ_i V_i b_i·w_i + Σ_b s_b t_b·w_b` over the components not fixed, with
/// `w_b = w_i + ∇_i w (x_b − x_i)`.
///
/// Fixed components are imposed by [`DirichletMethod`]: strongly, or by symmetric Nitsche per
/// fixed component `c` of sample `b`, with `t_c(u) = (σ_i(u) n_b)_c` and `γ = β E / h_i`
/// (`h_i` the spacing of the sample's node `i`, [`Discretisation::spacing_at`]):
/// `K += s_b [−t_c(u) w_{b,c} − t_c(w) u_{b,c} + γ u_{b,c} w_{b,c}]`,
/// `f += s_b [−t_c(w) ū_c + γ ū_c w_{b,c}]`.
#[derive(Clone, Copy, Debug)]
pub struct LinearElasticity<'a, const D: usize> {
    /// The material and model.
    pub material: Material,
    /// Body force density `b_i` per node.
    pub body_force: &'a [Point<D>],
    /// One condition per boundary sample.
    pub conditions: &'a [VectorCondition<D>],
    /// How fixed components are imposed.
    pub dirichlet: DirichletMethod,
}

/// A solved elasticity problem.
#[derive(Clone, Debug)]
pub struct ElasticitySolution<const D: usize> {
    /// `u_i`.
    pub u: Vec<Point<D>>,
    /// `(∇_i u)_cd = ∂u_c/∂x_d` by the discretisation's gradient.
    pub displacement_gradient: Vec<SMatrix<f64, D, D>>,
    /// `ε_i = sym(∇_i u)`.
    pub strain: Vec<SMatrix<f64, D, D>>,
    /// `σ_i = λ' tr(ε_i) I + 2μ ε_i` (in-plane part in 2D).
    pub stress: Vec<SMatrix<f64, D, D>>,
    /// Von Mises stress per node ([`Material::von_mises`]: plane strain includes
    /// `σ_zz = ν(σ_xx + σ_yy)`, plane stress `σ_zz = 0`).
    pub von_mises: Vec<f64>,
    /// `½ uᵀ K u` with the assembled `K` (Nitsche terms included if used).
    pub energy: f64,
    /// `K u − f` per node.
    pub residual: Vec<Point<D>>,
    /// Strongly constrained dofs `D i + c`, ascending.
    pub constrained: Vec<usize>,
    /// The solve.
    pub report: SolveReport,
}

impl<const D: usize> ElasticitySolution<D> {
    /// Builds the solution and its post-processing from the solved system.
    pub fn new(
        disc: &Discretisation<'_, D>,
        material: &Material,
        system: &LinearSystem,
        dofs: Vec<f64>,
        report: SolveReport,
    ) -> Self {
        let (energy, r, constrained) = system.post_process(&dofs);
        let to_points = |v: &[f64]| -> Vec<Point<D>> {
            v.chunks_exact(D)
                .map(Point::<D>::from_column_slice)
                .collect()
        };
        let components: Vec<Vec<Point<D>>> = (0..D)
            .map(|c| {
                let uc: Vec<f64> = dofs.iter().skip(c).step_by(D).copied().collect();
                disc.gradient.apply(disc.neighbours, &uc)
            })
            .collect();
        let displacement_gradient: Vec<SMatrix<f64, D, D>> = (0..disc.node_count())
            .map(|i| SMatrix::<f64, D, D>::from_fn(|c, d| components[c][i][d]))
            .collect();
        let strain: Vec<SMatrix<f64, D, D>> = displacement_gradient
            .iter()
            .map(|g| (g + g.transpose()) * 0.5)
            .collect();
        let stress: Vec<SMatrix<f64, D, D>> = strain.iter().map(|e| material.stress(e)).collect();
        Self {
            u: to_points(&dofs),
            von_mises: stress.iter().map(|s| material.von_mises(s)).collect(),
            displacement_gradient,
            strain,
            stress,
            energy,
            residual: to_points(&r),
            constrained,
            report,
        }
    }

    /// The reaction force `Σ (K u − f)_{(i, c)}` over the strongly constrained components of
    /// `nodes` (the force the supports exert on the body).
    pub fn reaction(&self, nodes: &[usize]) -> Point<D> {
        let mut force = Point::<D>::zeros();
        for &i in nodes {
            for c in 0..D {
                if self.constrained.binary_search(&(D * i + c)).is_ok() {
                    force[c] += self.residual[i][c];
                }
            }
        }
        force
    }

    /// The stress at the boundary samples `samples` of `disc`, recovered by linear
    /// extrapolation from their node `i = i(b)`, `σ_b = σ_i + ∇_i σ·(x_b − x_i)` (`∇_i σ` by the
    /// discretisation's gradient, applied to each component). At fitted samples `x_b = x_i` and
    /// `σ_b = σ_i`; at the boundary points of an embedded cloud this reads the stress on `∂Ω`,
    /// where a concentration peaks, rather than inside.
    pub fn boundary_stress(
        &self,
        disc: &Discretisation<'_, D>,
        samples: &[usize],
    ) -> Vec<SMatrix<f64, D, D>> {
        if samples.is_empty() {
            return Vec::new();
        }
        let gradients: Vec<Vec<Point<D>>> = (0..D * D)
            .map(|k| {
                let component: Vec<f64> = self.stress.iter().map(|s| s[(k / D, k % D)]).collect();
                disc.gradient.apply(disc.neighbours, &component)
            })
            .collect();
        samples
            .iter()
            .map(|&b| {
                let i = disc.boundary.node[b] as usize;
                let offset = disc.boundary.offset(b, disc.points);
                SMatrix::<f64, D, D>::from_fn(|r, c| {
                    self.stress[i][(r, c)] + gradients[r * D + c][i].dot(&offset)
                })
            })
            .collect()
    }
}

impl<const D: usize> LinearElasticity<'_, D> {
    /// Checks the inputs and the material against `disc` and that the conditions hold every
    /// rigid mode of every body (what [`LinearElasticity::assemble`] checks first), without
    /// assembling.
    ///
    /// # Errors
    /// Inconsistent inputs or material, [`EllipticError::RigidModesFree`].
    pub fn check(&self, disc: &Discretisation<'_, D>) -> Result<(), EllipticError> {
        disc.check()?;
        self.dirichlet.check()?;
        self.material.check::<D>()?;
        EllipticError::check_lengths([
            ("body force", self.body_force.len(), disc.node_count()),
            ("conditions", self.conditions.len(), disc.boundary.len()),
        ])?;
        let (bodies, body_of) = disc.sample_bodies();
        let mut fixed: Vec<Vec<(Point<D>, usize)>> = vec![Vec::new(); bodies];
        for (b, (condition, &body)) in self.conditions.iter().zip(&body_of).enumerate() {
            fixed[body].extend(
                (0..D)
                    .filter(|&c| condition.fixed[c].is_some())
                    .map(|c| (disc.boundary.position[b], c)),
            );
        }
        for (body, constraints) in fixed.iter().enumerate() {
            let free = free_rigid_modes(constraints);
            if free > 0 {
                return Err(EllipticError::RigidModesFree {
                    free,
                    modes: D * (D + 1) / 2,
                    body,
                    bodies,
                });
            }
        }
        Ok(())
    }

    /// Assembles `K`, `f` and the strong constraints on `pattern` (the 2-ring of
    /// `disc.neighbours`); dof `(i, c)` at `D i + c`.
    ///
    /// # Errors
    /// Inconsistent inputs or material, [`EllipticError::RigidModesFree`] (ill-posed), and the
    /// strong-Dirichlet errors of [`DirichletMethod::Strong`].
    pub fn assemble(
        &self,
        disc: &Discretisation<'_, D>,
        pattern: &Pattern,
    ) -> Result<LinearSystem, EllipticError> {
        self.check(disc)?;
        let mut constraints = Constraints::new(disc.node_count(), D);
        if self.dirichlet == DirichletMethod::Strong {
            for (b, cond) in self.conditions.iter().enumerate() {
                for (c, value) in cond.fixed.iter().enumerate() {
                    if let Some(value) = *value {
                        constraints.fix(disc, b, c, value)?;
                    }
                }
            }
        }
        let voigt = self.material.voigt_matrix(D);
        let (offsets, order) = disc.boundary.by_node(disc.node_count());
        let forms: Vec<LocalForm> = (0..disc.node_count())
            .into_par_iter()
            .map(|i| self.local_form(disc, &voigt, i, &order[offsets[i]..offsets[i + 1]]))
            .collect();
        let (matrix, rhs) = assemble(disc, pattern, D, &forms);
        Ok(LinearSystem {
            matrix,
            rhs,
            constraints: constraints.finish(),
        })
    }

    /// The Voigt strain rows `B_i` over the local dofs `D q + c`.
    fn strain_rows(g: &[Point<D>]) -> Vec<Vec<f64>> {
        voigt_pairs(D)
            .iter()
            .map(|&(c, d)| {
                let mut row = vec![0.0; g.len() * D];
                for (q, a) in g.iter().enumerate() {
                    if c == d {
                        row[q * D + c] = a[c];
                    } else {
                        row[q * D + c] = a[d];
                        row[q * D + d] = a[c];
                    }
                }
                row
            })
            .collect()
    }

    /// The local form of node `i` with its samples `samples`.
    fn local_form(
        &self,
        disc: &Discretisation<'_, D>,
        voigt: &DMatrix<f64>,
        i: usize,
        samples: &[usize],
    ) -> LocalForm {
        let g = disc.gradient_row(i);
        let width = g.len() * D;
        let b_rows = Self::strain_rows(&g);
        let b = DMatrix::from_fn(b_rows.len(), width, |r, k| b_rows[r][k]);
        let mut form = LocalBuilder::new(width);
        form.push(b_rows, voigt * disc.volumes[i]);
        for c in 0..D {
            form.load[c] += disc.volumes[i] * self.body_force[i][c];
        }
        // σ_v rows, D B_i, for the tractions of Nitsche samples.
        let stress_rows = voigt * &b;
        let pairs = voigt_pairs(D);
        let voigt_index = |c: usize, d: usize| {
            pairs
                .iter()
                .position(|&(p, q)| (p, q) == (c.min(d), c.max(d)))
                .unwrap_or(0)
        };
        for &s_index in samples {
            let cond = &self.conditions[s_index];
            let s = disc.boundary.measure[s_index];
            let n = disc.boundary.normal[s_index];
            let e = disc.boundary.value_row(s_index, &g, disc.points);
            for c in 0..D {
                let e_c = on_component(&e, D, c);
                match (cond.fixed[c], self.dirichlet) {
                    (None, _) => form.add_load(s * cond.traction[c], &e_c),
                    (Some(_), DirichletMethod::Strong) => {}
                    (Some(value), DirichletMethod::Nitsche { penalty }) => {
                        let traction: Vec<f64> = (0..width)
                            .map(|k| {
                                (0..D)
                                    .map(|d| n[d] * stress_rows[(voigt_index(c, d), k)])
                                    .sum()
                            })
                            .collect();
                        let gamma = penalty * self.material.young / disc.spacing_at(i);
                        form.add_load(s * gamma * value, &e_c);
                        form.add_load(-s * value, &traction);
                        form.push(
                            vec![e_c, traction],
                            DMatrix::from_row_slice(2, 2, &[s * gamma, -s, -s, 0.0]),
                        );
                    }
                }
            }
        }
        form.finish()
    }
}
