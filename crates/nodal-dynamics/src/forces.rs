//! Internal forces of a total-Lagrangian body as the exact negative gradient of its discrete
//! energy, so that the power balance `Σ_i v_i·f_i = −dE/dt` holds (`docs/theory.md` §6).
//!
//! With `u = x − X`, the deformation gradient of node `i` is
//! `F_i = I + Σ_j (u_j − u_i) ⊗ a_ij`, and the energy is
//! `E = Σ_i V_i ψ_i(F_i) + ½ Σ_i G_i Σ_j w_ij |r_ij|²`, `r_ij = (x_j − x_i) − F_i ΔX_ij`, with
//! `ψ_i` the law of the material of node `i` ([`Materials`]). The second term is the hourglass
//! control: `r_ij` is what the affine map `F_i` misses of the pair (zero for every affine
//! motion, rigid rotations included), `G_i = c_hg μ_i` its modulus on row `i`.
//! Writing `S_i = V_i P_i − G_i Σ_j w_ij r_ij ⊗ ΔX_ij` (`∂E/∂F_i`), the force on node `k` is
//!
//! `f_k = S_k Σ_j a_kj − Σ_j S_j a_jk + Σ_j [G_k w_kj (Δx − F_k ΔX) + G_j w_jk (Δx − F_j ΔX)]`,
//! `Δx = x_j − x_k`, `ΔX = X_j − X_k`,
//!
//! the stress part being the negative adjoint of the gradient. Both passes are gathers (each
//! node writes only its own entries), so parallel results equal serial ones bit for bit.

use rayon::prelude::*;

use nodal_core::Point;

use crate::body::Body;
use crate::material::Tensor;
use crate::materials::Materials;
use crate::plastic_history::{for_each_particle, respond, PlasticHistory, PlasticSlot};

/// Per-node results of a force evaluation, reused from step to step (no allocation per step).
#[derive(Clone, Debug, Default)]
pub struct Forces<const D: usize> {
    /// `F_i`.
    pub deformation: Vec<Tensor<D>>,
    /// `P_i`, the first Piola–Kirchhoff stress of the material.
    pub stress: Vec<Tensor<D>>,
    /// `S_i = ∂E/∂F_i`.
    work_conjugate: Vec<Tensor<D>>,
    /// `V_i ψ_i(F_i) + ½ G_i Σ_j w_ij |r_ij|²`.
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
            energy: vec![0.0; n],
            force: vec![Point::<D>::zeros(); n],
        }
    }

    /// Evaluates everything at positions `x`, node `i` of material `materials.at(i)` with
    /// hourglass modulus `G_i = hourglass[i]`; a plastic body returns each node from its
    /// committed state into its current one ([`PlasticHistory`]).
    pub fn evaluate(
        &mut self,
        body: &Body<D>,
        materials: &Materials,
        hourglass: &[f64],
        plastic: Option<&mut PlasticHistory>,
        x: &[Point<D>],
    ) {
        let reference = &body.reference;
        let node =
            |i: usize,
             (((f, p), s), e): (((&mut Tensor<D>, &mut Tensor<D>), &mut Tensor<D>), &mut f64),
             slot: PlasticSlot<'_>| {
                let row = body.row(i);
                let ui = x[i] - reference[i];
                let mut gradient = Tensor::<D>::identity();
                for pair in row {
                    let j = pair.j as usize;
                    gradient += (x[j] - reference[j] - ui) * pair.a.transpose();
                }
                let (density, stress) = respond(materials.at(i), &gradient, slot);
                let mut conjugate = stress * body.volumes[i];
                let mut hourglass_energy = 0.0;
                for pair in row {
                    let r = x[pair.j as usize] - x[i] - gradient * pair.offset;
                    let gw = hourglass[i] * pair.weight;
                    conjugate -= (r * gw) * pair.offset.transpose();
                    hourglass_energy += gw * r.norm_squared();
                }
                *f = gradient;
                *p = stress;
                *s = conjugate;
                *e = body.volumes[i] * density + 0.5 * hourglass_energy;
            };
        let outputs = self
            .deformation
            .par_iter_mut()
            .zip(&mut self.stress)
            .zip(&mut self.work_conjugate)
            .zip(&mut self.energy);
        for_each_particle(plastic, outputs, node);
        let (deformation, conjugate) = (&self.deformation, &self.work_conjugate);
        self.force
            .par_iter_mut()
            .enumerate()
            .for_each(|(k, force)| {
                let fk = &deformation[k];
                let mut total = conjugate[k] * body.gradient_sums[k];
                for pair in body.row(k) {
                    let j = pair.j as usize;
                    let dx = x[j] - x[k];
                    total -= conjugate[j] * pair.a_reverse;
                    total += (dx - fk * pair.offset) * (hourglass[k] * pair.weight)
                        + (dx - deformation[j] * pair.offset)
                            * (hourglass[j] * pair.weight_reverse);
                }
                *force = total;
            });
    }

    /// `E = Σ_i e_i`, summed in node order (independent of the thread count).
    pub fn total_energy(&self) -> f64 {
        self.energy.iter().sum()
    }
}
