//! Hourglass control, as in the total-Lagrangian formulation and on its fixed pairs (those of
//! the reference configuration): the stored energy has the extra term
//! `½ Σ_i G_i Σ_j w_ij |r_ij|²`, `r_ij = (x_j − x_i) − ½ (F_i + F_j) ΔX_ij` (what the trapezoidal
//! rule on the two ends' integrated `F` misses of the pair; zero for every affine motion, and for
//! the curvature of a smooth flow where `F` is exact on it), `ΔX_ij = X_j − X_i`,
//! `w_ij = V⁰_i V⁰_j W(|ΔX_ij|) / (σ⁰_i |ΔX_ij|²)`, `σ⁰_i = Σ_k V⁰_k W(|ΔX_ik|)` (with `k = i`).
//! As `r_ji = −r_ij`, a pair carries `c_ij = G_i w_ij + G_j w_ji`. The energy's `F`-derivative
//! adds `−½ Σ_j c_ij r_ij ⊗ ΔX_ij Fᵀ_i` to `V_i σ_i` in the forces above, its position
//! derivative adds `Σ_j c_kj r_kj` to `f_k`, so the power balance still holds exactly. Without it the cloud has zero-energy (pairing) modes in which it
//! stretches while `F` does not, which the tension instability feeds.
//!

use nodal_core::kernel::PairKernels;
use nodal_core::neighbours::Neighbours;
use nodal_core::Point;

use crate::forces::pair_misfit;
use crate::stability::{half_pair_weights, hourglass_frequency};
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
        let weights: Vec<(f64, f64)> = weights
            .iter()
            .zip(reverse)
            .map(|(w, &p)| (*w, weights[p]))
            .collect();
        let active = moduli.iter().any(|&g| g != 0.0);
        let frequency = if active {
            let (offsets, neighbours) = (pairs.offsets(), pairs.indices());
            hourglass_frequency(
                reference,
                masses,
                offsets,
                neighbours,
                a,
                &half_pair_weights(offsets, neighbours, &weights, &moduli),
                1.0,
            )
        } else {
            0.0
        };
        Self {
            weights,
            moduli,
            active,
            frequency,
        }
    }

    /// `(½ Σ_j c_ij r_ij ⊗ ΔX_ij, G_i Σ_j w_ij |r_ij|²)` of particle `i` on the reference
    /// `pairs` at positions `x` with the integrated `F` of every particle in `deformation`: the
    /// term subtracted from `V_i σ_i` (before `Fᵀ_i`) and twice its stored energy.
    pub fn stress_term<const D: usize>(
        &self,
        pairs: &Neighbours,
        i: usize,
        x: &[Point<D>],
        reference: &[Point<D>],
        deformation: &[Tensor<D>],
    ) -> (Tensor<D>, f64) {
        let mut conjugate = Tensor::<D>::zeros();
        let mut energy = 0.0;
        if self.active {
            let range = pairs.offsets()[i]..pairs.offsets()[i + 1];
            for (&j, (w, w_reverse)) in pairs.neighbours(i).iter().zip(&self.weights[range]) {
                let j = j as usize;
                let offset = reference[j] - reference[i];
                let r = pair_misfit(x[j] - x[i], &deformation[i], &deformation[j], &offset);
                let half_c = 0.5 * (self.moduli[i] * w + self.moduli[j] * w_reverse);
                conjugate += (r * half_c) * offset.transpose();
                energy += self.moduli[i] * w * r.norm_squared();
            }
        }
        (conjugate, energy)
    }

    /// Adds `Σ_j c_kj r_kj` (reference `pairs`) to `total`, the force on particle `k` at
    /// positions `x` with the integrated `F` of every particle in `deformation`.
    pub fn add_force<const D: usize>(
        &self,
        pairs: &Neighbours,
        k: usize,
        total: &mut Point<D>,
        x: &[Point<D>],
        reference: &[Point<D>],
        deformation: &[Tensor<D>],
    ) {
        if !self.active {
            return;
        }
        let range = pairs.offsets()[k]..pairs.offsets()[k + 1];
        for (&j, (w, w_reverse)) in pairs.neighbours(k).iter().zip(&self.weights[range]) {
            let j = j as usize;
            let offset = reference[j] - reference[k];
            let r = pair_misfit(x[j] - x[k], &deformation[k], &deformation[j], &offset);
            *total += r * (self.moduli[k] * w + self.moduli[j] * w_reverse);
        }
    }
}
