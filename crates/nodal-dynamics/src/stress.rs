//! Stress post-processing: the Cauchy stress of every particle in 3D (plane strain in 2D), its
//! von Mises equivalent and the Jacobian, as a run's frames show them.

use crate::material::{cauchy_stress, Material};
use crate::materials::Materials;
use crate::plasticity::PlasticState;
use crate::tensor::determinant;
use crate::Tensor;

pub use crate::tensor::embed;

/// The Cauchy stress `σ = P(F) Fᵀ / J` of `material` at `F` in the plastic state `state` (the
/// virgin one for `None`), with `F` embedded in 3D ([`embed`]), so a 2D run gives its
/// plane-strain `σ_zz`.
pub fn embedded_cauchy_stress<const D: usize>(
    material: &Material,
    f: &Tensor<D>,
    state: Option<&PlasticState>,
) -> Tensor<3> {
    let f3 = embed(f);
    let p = material.elastic_stress(&f3, state.unwrap_or(&PlasticState::default()));
    cauchy_stress(&p, &f3)
}

/// [`embedded_cauchy_stress`] of every particle `i`, of material `materials.at(i)`, at `F_i`, in
/// its plastic state `plastic[i]` (if the body is plastic).
///
/// # Panics
/// If `materials`, `deformation` and `plastic` differ in length.
pub fn cauchy_stresses<const D: usize>(
    materials: &Materials,
    deformation: &[Tensor<D>],
    plastic: Option<&[PlasticState]>,
) -> Vec<Tensor<3>> {
    assert_eq!(materials.len(), deformation.len(), "one F per particle");
    if let Some(states) = plastic {
        assert_eq!(
            states.len(),
            deformation.len(),
            "one plastic state per particle"
        );
    }
    deformation
        .iter()
        .enumerate()
        .map(|(i, f)| embedded_cauchy_stress(materials.at(i), f, plastic.map(|s| &s[i])))
        .collect()
}

/// The von Mises stress `σ_vm = √(3/2 s:s)`, `s = σ − tr(σ)/3 I`.
pub fn von_mises(sigma: &Tensor<3>) -> f64 {
    let deviator = sigma - Tensor::<3>::identity() * (sigma.trace() / 3.0);
    (1.5 * deviator.norm_squared()).sqrt()
}

/// `J_i = det F_i`.
pub fn jacobians<const D: usize>(deformation: &[Tensor<D>]) -> Vec<f64> {
    deformation.iter().map(determinant).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::MaterialModel;

    #[test]
    fn uniaxial_small_strain_matches_hooke() {
        let material = Material::from_young_poisson(MaterialModel::LinearElastic, 200.0, 0.25, 1.0);
        let mut f = Tensor::<2>::identity();
        f[(0, 0)] += 1e-3;
        let sigma = embedded_cauchy_stress(&material, &f, None);
        let (lambda, mu) = (material.lambda, material.mu);
        // Plane strain: σ_xx = (λ + 2μ) ε, σ_yy = σ_zz = λ ε (to first order in ε).
        assert!((sigma[(0, 0)] - (lambda + 2.0 * mu) * 1e-3).abs() < 1e-3 * sigma[(0, 0)]);
        assert!((sigma[(2, 2)] - lambda * 1e-3).abs() < 2e-3 * sigma[(2, 2)]);
        let expected = ((sigma[(0, 0)] - sigma[(1, 1)]).powi(2)
            + (sigma[(1, 1)] - sigma[(2, 2)]).powi(2)
            + (sigma[(2, 2)] - sigma[(0, 0)]).powi(2))
            * 0.5;
        assert!((von_mises(&sigma) - expected.sqrt()).abs() < 1e-12 * expected.sqrt());
    }
}
