//! The uniform pressure `P_u` (`docs/theory.md` §6) is a stress `−P_u I` added in the momentum balance, minus the same
//! pressure acting from outside on the current boundary:
//! `f_k += −P_u (g_k − cof(F_k) g⁰_k)`, with `g_k = V_k Σ_j a_kj − Σ_j V_j a_jk`, the force of a
//! unit pressure through the negative adjoint (`g_k = −V_k (∇*1)_k` away from the boundary, so
//! zero inside a compatible cloud), and `g⁰_k` its value in the reference configuration,
//! carried to the current one by Nanson's formula (`cof F = J F⁻ᵀ` maps reference area vectors
//! to current ones). A stress-free body at rest feels no force and does not inflate; in the
//! particle interactions the stress becomes `σ − P_u I`, which a large enough `P_u` keeps
//! compressive — the classical cure of the tension instability (Swegle et al. 1995) — and an
//! incompatible arrangement feels a net push toward compatibility.
//! It does not derive from the stored energy: its work enters the balance as external work.

use rayon::prelude::*;

use nodal_core::neighbours::Neighbours;
use nodal_core::Point;

use crate::tensor::cofactor;
use crate::Tensor;

/// `g_k = V_k Σ_j a_kj − Σ_j V_j a_jk`: the force of a unit uniform pressure through the negative
/// adjoint of the gradient `a` on `neighbours` (`reverse` pairs, volumes `V`), into `g`.
pub(super) fn pressure_vectors<const D: usize>(
    neighbours: &Neighbours,
    reverse: &[usize],
    a: &[Point<D>],
    volumes: &[f64],
    g: &mut [Point<D>],
) {
    let offsets = neighbours.offsets();
    g.par_iter_mut().enumerate().for_each(|(k, g)| {
        let range = offsets[k]..offsets[k + 1];
        let own: Point<D> = a[range.clone()].iter().sum::<Point<D>>() * volumes[k];
        *g = neighbours
            .neighbours(k)
            .iter()
            .zip(&reverse[range])
            .fold(own, |g, (&j, &p)| g - a[p] * volumes[j as usize]);
    });
}

/// The uniform pressure `P_u` with the reference vectors `g⁰_k`.
#[derive(Clone, Debug)]
pub(super) struct UniformPressure<const D: usize> {
    /// `P_u`.
    pub pressure: f64,
    /// `g⁰_k`.
    pub reference_drive: Vec<Point<D>>,
}

impl<const D: usize> UniformPressure<D> {
    /// Adds `−P_u (g_k − cof(F_k) g⁰_k)` to `total`, `g_k` of the current gradient.
    pub fn add_force(&self, k: usize, total: &mut Point<D>, f_k: &Tensor<D>, g_k: &Point<D>) {
        *total += (cofactor(f_k) * self.reference_drive[k] - g_k) * self.pressure;
    }
}
