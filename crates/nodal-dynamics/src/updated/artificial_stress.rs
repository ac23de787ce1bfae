//! The Monaghan–Gray artificial stress (Gray, Monaghan & Swift 2001), the classical cure of the
//! tension instability that the uniform pressure is compared with:
//! `f_k += Σ_j V_k V_j (R_k + R_j) (W_kj / W(h))^n ∇W_kj`, with `R_i = −ε ⟨σ_i⟩₊` the tensile
//! part of the Cauchy stress (its positive principal components), `h` the spacing. It is a force
//! that does not derive from the stored energy: its work enters the balance as external work.

use rayon::prelude::*;

use nodal_core::kernel::PairKernels;
use nodal_core::neighbours::Neighbours;
use nodal_core::Point;

use crate::tensor::determinant;
use crate::Tensor;

/// The tensile part `⟨σ⟩₊ = Σ_a max(s_a, 0) e_a ⊗ e_a` of a symmetric tensor.
pub fn tensile_part<const D: usize>(sigma: &Tensor<D>) -> Tensor<D> {
    let mut full = nalgebra::Matrix3::<f64>::zeros();
    for a in 0..D {
        for b in 0..D {
            full[(a, b)] = 0.5 * (sigma[(a, b)] + sigma[(b, a)]);
        }
    }
    let eigen = full.symmetric_eigen();
    let mut positive = nalgebra::Matrix3::<f64>::zeros();
    for (k, value) in eigen.eigenvalues.iter().enumerate() {
        if *value > 0.0 {
            let e = eigen.eigenvectors.column(k);
            positive += e * e.transpose() * *value;
        }
    }
    let mut out = Tensor::<D>::zeros();
    for a in 0..D {
        for b in 0..D {
            out[(a, b)] = positive[(a, b)];
        }
    }
    out
}

/// The artificial stress `(ε, n)` of one evaluation: `R_i` per particle and `W(h)`.
pub(super) struct ArtificialStress<const D: usize> {
    /// `R_i = −ε ⟨σ_i⟩₊`.
    r: Vec<Tensor<D>>,
    /// `n`.
    exponent: f64,
    /// `W(h)`.
    w_h: f64,
}

impl<const D: usize> ArtificialStress<D> {
    /// `R_i` of the particles whose `(F_i, V_i σ_i)` are `updated`, reference volumes `V⁰_i`.
    pub fn new(
        (epsilon, exponent): (f64, f64),
        updated: &[(Tensor<D>, Tensor<D>, f64)],
        reference_volumes: &[f64],
        w_h: f64,
    ) -> Self {
        let r = updated
            .par_iter()
            .zip(reference_volumes.par_iter())
            .map(|((f, conjugate, _), v0)| {
                let sigma = conjugate / (determinant(f) * v0);
                tensile_part(&sigma) * (-epsilon)
            })
            .collect();
        Self { r, exponent, w_h }
    }

    /// Adds the force on particle `k` to `total`, on the current pairs and kernels.
    pub fn add_force(
        &self,
        k: usize,
        total: &mut Point<D>,
        neighbours: &Neighbours,
        kernels: &PairKernels<D>,
        updated: &[(Tensor<D>, Tensor<D>, f64)],
        reference_volumes: &[f64],
    ) {
        let (r, n, w_h) = (&self.r, &self.exponent, &self.w_h);
        let offsets = neighbours.offsets();
        let volume_k = determinant(&updated[k].0) * reference_volumes[k];
        let range = offsets[k]..offsets[k + 1];
        for ((&j, w), g) in neighbours
            .neighbours(k)
            .iter()
            .zip(&kernels.value[range.clone()])
            .zip(&kernels.gradient[range])
        {
            let j = j as usize;
            let volume_j = determinant(&updated[j].0) * reference_volumes[j];
            let weight = volume_k * volume_j * (w / w_h).powf(*n);
            *total += (r[k] + r[j]) * g * weight;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tensile_part_keeps_the_positive_principal_stresses() {
        // σ = R diag(3, −2) Rᵀ with R a rotation by 0.3.
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let r = Tensor::<2>::new(c, -s, s, c);
        let sigma = r * Tensor::<2>::new(3.0, 0.0, 0.0, -2.0) * r.transpose();
        let expected = r * Tensor::<2>::new(3.0, 0.0, 0.0, 0.0) * r.transpose();
        assert!((tensile_part(&sigma) - expected).norm() < 1e-12);
        assert_eq!(
            tensile_part(&(-Tensor::<3>::identity())),
            Tensor::<3>::zeros()
        );
        let tension = Tensor::<3>::identity() * 2.0;
        assert!((tensile_part(&tension) - tension).norm() < 1e-12);
    }
}
