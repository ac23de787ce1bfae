//! Internal forces of a total-Lagrangian body as the exact negative gradient of its discrete
//! energy, so that the power balance `Σ_i v_i·f_i = −dE/dt` holds (`docs/theory.md` §6).
//!
//! With `u = x − X`, the deformation gradient of node `i` is
//! `F_i = I + Σ_j (u_j − u_i) ⊗ a_ij`, and the energy is
//! `E = Σ_i V_i ψ_i(F_i) + ¼ Σ_i Σ_j c_ij |r_ij|²`, `r_ij = (x_j − x_i) − ½ (F_i + F_j) ΔX_ij`,
//! with `ψ_i` the law of the material of node `i` ([`Materials`]). The second term is the
//! hourglass control: `r_ij` is what the trapezoidal rule on the two ends' `F` misses of the pair,
//! zero for every motion whose `F` is affine where the gradient is exact on it (quadratic
//! motions, on symmetric stencils), so it resists the zero-energy modes, which `F` does not see,
//! and not the curvature of a smooth flow (Ganzenmüller 2015 also averages both ends' `F`).
//! Each pair carries the stiffness `c_ij = G_i w_ij + G_j w_ji = c_ji` ([`Body::hourglass_stiffness`],
//! `G_i = c_hg μ_i` the modulus of row `i`), counted once per direction with half its energy;
//! as `r_ji = −r_ij` this is `½ Σ_i G_i Σ_j w_ij |r_ij|²`. Writing
//! `S_i = V_i P_i − ½ Σ_j c_ij r_ij ⊗ ΔX_ij` (`∂E/∂F_i`), the force on node `k` is
//!
//! `f_k = S_k Σ_j a_kj − Σ_j S_j a_jk + h_k`, `h_k = Σ_j c_kj r_kj`,
//!
//! the stress part being the negative adjoint of the gradient. The three passes (`F`; then `S`
//! and the hourglass force `h`, which read the same misfits; then `f`) are gathers (each node
//! writes only its own entries), so parallel results equal serial ones bit for bit. Each pass
//! streams only the pair arrays it reads: `j, a_ij` for `F`, `j, c_ij` for `S` and `h`,
//! `j, a_ji` for `f` (`ΔX_ij` is recomputed from the positions).

use rayon::prelude::*;

use nodal_core::Point;

use crate::body::Body;
use crate::material::Tensor;
use crate::materials::Materials;
use crate::plastic_history::{for_each_particle, respond, PlasticHistory, PlasticSlot};

/// `r_ij = Δx − ½ (F_i + F_j) ΔX`, the hourglass misfit of a pair with `Δx = x_j − x_i` and
/// `ΔX = X_j − X_i` (module documentation).
pub(crate) fn pair_misfit<const D: usize>(
    dx: Point<D>,
    fi: &Tensor<D>,
    fj: &Tensor<D>,
    offset: &Point<D>,
) -> Point<D> {
    dx - (fi + fj) * (0.5 * offset)
}

/// Per-node results of a force evaluation, reused from step to step (no allocation per step).
#[derive(Clone, Debug, Default)]
pub struct Forces<const D: usize> {
    /// `F_i`.
    pub deformation: Vec<Tensor<D>>,
    /// `P_i`, the first Piola–Kirchhoff stress of the material.
    pub stress: Vec<Tensor<D>>,
    /// `S_i = ∂E/∂F_i`.
    work_conjugate: Vec<Tensor<D>>,
    /// `h_i = Σ_j c_ij r_ij`, the hourglass part of `f_i`.
    hourglass_force: Vec<Point<D>>,
    /// `e_i = V_i ψ_i(F_i) + ¼ Σ_j c_ij |r_ij|²` (half of each pair's control energy at each end).
    pub energy: Vec<f64>,
    /// `f_i = −∂E/∂x_i`.
    pub force: Vec<Point<D>>,
}

impl<const D: usize> Forces<D> {
    /// Storage for `body`.
    pub fn new(body: &Body<D>) -> Self {
        let n = body.len();
        Self {
            deformation: vec![Tensor::<D>::identity(); n],
            stress: vec![Tensor::<D>::zeros(); n],
            work_conjugate: vec![Tensor::<D>::zeros(); n],
            hourglass_force: vec![Point::<D>::zeros(); n],
            energy: vec![0.0; n],
            force: vec![Point::<D>::zeros(); n],
        }
    }

    /// Evaluates everything at positions `x`, node `i` of material `materials.at(i)`, pair `k`
    /// of hourglass stiffness `c_ij = stiffness[k]` ([`Body::hourglass_stiffness`]); a plastic
    /// body returns each node from its committed state into its current one ([`PlasticHistory`]).
    pub fn evaluate(
        &mut self,
        body: &Body<D>,
        materials: &Materials,
        stiffness: &[f64],
        plastic: Option<&mut PlasticHistory>,
        x: &[Point<D>],
    ) {
        assert_eq!(
            stiffness.len(),
            body.gradient.len(),
            "one stiffness per pair"
        );
        let reference = &body.reference;
        let (neighbours, gradient) = (body.neighbours.indices(), &body.gradient);
        self.deformation
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, f)| {
                let ui = x[i] - reference[i];
                *f = Tensor::<D>::identity();
                for k in body.row(i) {
                    let j = neighbours[k] as usize;
                    *f += (x[j] - reference[j] - ui) * gradient[k].transpose();
                }
            });
        let deformation = &self.deformation;
        let node =
            |i: usize,
             (((p, s), h), e): (((&mut Tensor<D>, &mut Tensor<D>), &mut Point<D>), &mut f64),
             slot: PlasticSlot<'_>| {
                let (density, stress) = respond(materials.at(i), &deformation[i], slot);
                let mut conjugate = stress * body.volumes[i];
                let mut hourglass = Point::<D>::zeros();
                let mut hourglass_energy = 0.0;
                for k in body.row(i) {
                    let j = neighbours[k] as usize;
                    let offset = reference[j] - reference[i];
                    let r = pair_misfit(x[j] - x[i], &deformation[i], &deformation[j], &offset);
                    let cr = r * stiffness[k];
                    conjugate -= (0.5 * cr) * offset.transpose();
                    hourglass += cr;
                    hourglass_energy += cr.dot(&r);
                }
                *p = stress;
                *s = conjugate;
                *h = hourglass;
                *e = body.volumes[i] * density + 0.25 * hourglass_energy;
            };
        let outputs = self
            .stress
            .par_iter_mut()
            .zip(&mut self.work_conjugate)
            .zip(&mut self.hourglass_force)
            .zip(&mut self.energy);
        for_each_particle(plastic, outputs, node);
        let (conjugate, hourglass) = (&self.work_conjugate, &self.hourglass_force);
        let gradient_reverse = &body.gradient_reverse;
        self.force
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, force)| {
                let mut total = conjugate[i] * body.gradient_sums[i] + hourglass[i];
                for k in body.row(i) {
                    total -= conjugate[neighbours[k] as usize] * gradient_reverse[k];
                }
                *force = total;
            });
    }

    /// `E = Σ_i e_i`, summed in node order (independent of the thread count).
    pub fn total_energy(&self) -> f64 {
        self.energy.iter().sum()
    }
}
