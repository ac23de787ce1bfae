//! Hourglass control, as in the total-Lagrangian formulation and on its fixed pairs (those of
//! the reference configuration): the stored energy has the extra term
//! `½ Σ_i G_i Σ_j w_ij |r_ij|²`, `r_ij = (x_j − x_i) − F_i ΔX_ij` (what the integrated `F_i`
//! misses of the pair; zero for every affine motion), `ΔX_ij = X_j − X_i`,
//! `w_ij = V⁰_i V⁰_j W(|ΔX_ij|) / (σ⁰_i |ΔX_ij|²)`, `σ⁰_i = Σ_k V⁰_k W(|ΔX_ik|)` (with `k = i`).
//! Its `F`-derivative adds `−G_i Σ_j w_ij r_ij ⊗ ΔX_ij Fᵀ_i` to `V_i σ_i` in the forces above,
//! its position derivative adds `Σ_j [G_k w_kj r_kj − G_j w_jk r_jk]` to `f_k`, so the power balance
//! still holds exactly. Without it the cloud has zero-energy (pairing) modes in which it
//! stretches while `F` does not, which the tension instability feeds.
//!

use nodal_core::kernel::PairKernels;
use nodal_core::neighbours::Neighbours;
use nodal_core::Point;

use crate::stability::hourglass_frequency;
use crate::Tensor;

/// The hourglass control of an updated-Lagrangian body.
#[derive(Clone, Debug)]
pub(crate) struct HourglassControl {
    /// `w_ij` on the reference pairs, and `w_ji` at the same place.
    weights: Vec<(f64, f64)>,
    /// `G_i = c_hg μ_i` of every particle (all 0: no control).
    pub moduli: Vec<f64>,
    /// Whether some `G_i` is not 0.
    active: bool,
    /// `ω_hg` of [`Formulation::hourglass_frequency`](crate::Formulation::hourglass_frequency),
    /// on the reference pairs and gradient (0 without the control).
    pub frequency: f64,
}

impl HourglassControl {
    /// The control of moduli `G_i` on the reference `pairs` (their `reverse` pairs) of particles
    /// at `reference` with volumes `V⁰_i`, masses, the pair kernels and the gradient `a` of the
    /// reference configuration.
    #[allow(clippy::too_many_arguments)]
    pub fn new<const D: usize>(
        pairs: &Neighbours,
        reverse: &[usize],
        reference: &[Point<D>],
        volumes: &[f64],
        masses: &[f64],
        kernels: &PairKernels<D>,
        a: &[Point<D>],
        moduli: Vec<f64>,
    ) -> Self {
        let n = reference.len();
        let nb = pairs;
        let range = |i: usize| nb.offsets()[i]..nb.offsets()[i + 1];
        let sums: Vec<f64> = (0..n)
            .map(|i| {
                nb.neighbours(i)
                    .iter()
                    .zip(&kernels.value[range(i)])
                    .fold(kernels.self_value[i] * volumes[i], |sum, (&j, w)| {
                        sum + w * volumes[j as usize]
                    })
            })
            .collect();
        let weights: Vec<f64> = (0..n)
            .flat_map(|i| {
                nb.neighbours(i)
                    .iter()
                    .zip(&kernels.value[range(i)])
                    .map(|(&j, w)| {
                        let j = j as usize;
                        let distance_squared = (reference[j] - reference[i]).norm_squared();
                        volumes[i] * volumes[j] * w / (sums[i] * distance_squared)
                    })
                    .collect::<Vec<_>>()
            })
            .collect();
        let active = moduli.iter().any(|&g| g != 0.0);
        let frequency = if active {
            hourglass_frequency(
                reference,
                masses,
                pairs.offsets(),
                pairs.indices(),
                a,
                &weights,
                &moduli,
            )
        } else {
            0.0
        };
        Self {
            weights: weights
                .iter()
                .zip(reverse)
                .map(|(w, &p)| (*w, weights[p]))
                .collect(),
            moduli,
            active,
            frequency,
        }
    }

    /// `(G_i Σ_j w_ij r_ij ⊗ ΔX_ij, G_i Σ_j w_ij |r_ij|²)` of particle `i` on the reference
    /// `pairs` at positions `x` with `F_i = f`: the term subtracted from `V_i σ_i` (before
    /// `Fᵀ_i`) and twice its stored energy.
    pub fn stress_term<const D: usize>(
        &self,
        pairs: &Neighbours,
        i: usize,
        x: &[Point<D>],
        reference: &[Point<D>],
        f: &Tensor<D>,
    ) -> (Tensor<D>, f64) {
        let mut conjugate = Tensor::<D>::zeros();
        let mut energy = 0.0;
        if self.active {
            let range = pairs.offsets()[i]..pairs.offsets()[i + 1];
            for (&j, (w, _)) in pairs.neighbours(i).iter().zip(&self.weights[range]) {
                let j = j as usize;
                let offset = reference[j] - reference[i];
                let r = x[j] - x[i] - f * offset;
                let gw = self.moduli[i] * w;
                conjugate += (r * gw) * offset.transpose();
                energy += gw * r.norm_squared();
            }
        }
        (conjugate, energy)
    }

    /// Adds `Σ_j [G_k w_kj r_kj − G_j w_jk r_jk]` (reference `pairs`) to `total`, the force on particle `k` at positions
    /// `x` with the updated `F_j` in `updated`.
    pub fn add_force<const D: usize>(
        &self,
        pairs: &Neighbours,
        k: usize,
        total: &mut Point<D>,
        x: &[Point<D>],
        reference: &[Point<D>],
        updated: &[(Tensor<D>, Tensor<D>, f64)],
    ) {
        if !self.active {
            return;
        }
        let range = pairs.offsets()[k]..pairs.offsets()[k + 1];
        for (&j, (w, w_reverse)) in pairs.neighbours(k).iter().zip(&self.weights[range]) {
            let j = j as usize;
            let (dx, offset) = (x[j] - x[k], reference[j] - reference[k]);
            *total += (dx - updated[k].0 * offset) * (self.moduli[k] * w)
                + (dx - updated[j].0 * offset) * (self.moduli[j] * w_reverse);
        }
    }
}
