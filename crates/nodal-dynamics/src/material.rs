//! Hyperelastic materials: a stored energy `ψ(F)` per unit reference volume and its first
//! Piola–Kirchhoff stress `P = ∂ψ/∂F`, in 2D (plane strain) and 3D.

use crate::plasticity::{return_map, PlasticState, J2};
use crate::tensor::{cofactor, determinant, embed, restrict};

// Defined in `tensor` (the materials use it, not the reverse); kept at `material::Tensor` too.
pub use crate::tensor::Tensor;

/// The constitutive law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaterialModel {
    /// Small-strain linear elasticity, `ε = sym(F) − I`, `ψ = λ/2 (tr ε)² + μ ε:ε`, `P = σ`
    /// (for validation at small amplitude: not objective under large rotations).
    LinearElastic,
    /// Saint Venant–Kirchhoff, `E = (FᵀF − I)/2`, `ψ = λ/2 (tr E)² + μ E:E`, `P = F S`,
    /// `S = λ tr E I + 2μ E`.
    SaintVenantKirchhoff,
    /// Compressible neo-Hookean, `ψ = μ/2 (tr FᵀF − D) − μ ln J + λ/2 (ln J)²`,
    /// `P = μ (F − F⁻ᵀ) + λ ln J F⁻ᵀ`, `J = det F`.
    NeoHookean,
    /// Hencky, on the logarithmic strain of `b = F Fᵀ = Σ λ_A² n_A ⊗ n_A`: `ε_A = ln λ_A`,
    /// `θ = ln J`, `e_A = ε_A − θ/3`, `ψ = K θ²/2 + μ |e|²`, Kirchhoff stress
    /// `τ = Σ_A (K θ + 2μ e_A) n_A ⊗ n_A`, `P = τ F⁻ᵀ`. The elastic law of J2 plasticity
    /// ([`crate::plasticity`]), where `b` is the elastic `bᵉ`.
    Hencky,
}

impl MaterialModel {
    /// The name used in case files.
    pub fn name(self) -> &'static str {
        match self {
            Self::LinearElastic => "linear_elastic",
            Self::SaintVenantKirchhoff => "saint_venant_kirchhoff",
            Self::NeoHookean => "neo_hookean",
            Self::Hencky => "hencky",
        }
    }

    /// Parses [`name`](Self::name).
    pub fn from_name(name: &str) -> Option<Self> {
        [
            Self::LinearElastic,
            Self::SaintVenantKirchhoff,
            Self::NeoHookean,
            Self::Hencky,
        ]
        .into_iter()
        .find(|m| m.name() == name)
    }
}

/// A material: model, Lamé constants, reference density and, for an elastoplastic one, its
/// yield law. In 2D the kinematics are plane strain (the out-of-plane stretch is 1), so `λ` and
/// `μ` keep their 3D values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// The constitutive law.
    pub model: MaterialModel,
    /// First Lamé constant `λ = E ν / ((1 + ν)(1 − 2ν))` (pressure units).
    pub lambda: f64,
    /// Shear modulus `μ = E / (2(1 + ν))` (pressure units).
    pub mu: f64,
    /// Reference density `ρ₀` (mass per reference volume).
    pub density: f64,
    /// Von Mises yield with hardening, on the [`MaterialModel::Hencky`] law (`None`: elastic).
    pub plasticity: Option<J2>,
}

impl Material {
    /// From Young's modulus `E`, Poisson's ratio `ν` and density.
    pub fn from_young_poisson(
        model: MaterialModel,
        young: f64,
        poisson: f64,
        density: f64,
    ) -> Self {
        Self {
            model,
            lambda: young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson)),
            mu: young / (2.0 * (1.0 + poisson)),
            density,
            plasticity: None,
        }
    }

    /// The same elastic constants and density with J2 plasticity: the model becomes
    /// [`MaterialModel::Hencky`], the elastic law of the return map.
    pub fn with_plasticity(self, law: J2) -> Self {
        Self {
            model: MaterialModel::Hencky,
            plasticity: Some(law),
            ..self
        }
    }

    /// Young's modulus `E = μ (3λ + 2μ)/(λ + μ)`.
    pub fn young(&self) -> f64 {
        self.mu * (3.0 * self.lambda + 2.0 * self.mu) / (self.lambda + self.mu)
    }

    /// The bulk modulus `K = λ + 2μ/3`.
    pub fn bulk_modulus(&self) -> f64 {
        self.lambda + 2.0 * self.mu / 3.0
    }

    /// The dilatational wave speed `c = √((λ + 2μ)/ρ₀)`, which bounds the time step.
    pub fn wave_speed(&self) -> f64 {
        ((self.lambda + 2.0 * self.mu) / self.density).sqrt()
    }

    /// `ψ`, `P` and the plastic state after the step that reaches `F` from the state
    /// `committed`: the return map ([`crate::plasticity::return_map`], in 3D, `F` embedded in
    /// plane strain) for a plastic material, [`energy_and_stress`](Self::energy_and_stress) and
    /// the unchanged state otherwise.
    pub fn respond<const D: usize>(
        &self,
        f: &Tensor<D>,
        committed: &PlasticState,
    ) -> (f64, Tensor<D>, PlasticState) {
        match &self.plasticity {
            Some(law) => hencky(self, f, committed, Some(law)),
            None => {
                let (energy, stress) = self.energy_and_stress(f);
                (energy, stress, *committed)
            }
        }
    }

    /// `P` of the elastic law at `F` in the plastic state `state`, without a return (the stress
    /// that a state reached by [`respond`](Self::respond) carries).
    pub fn elastic_stress<const D: usize>(&self, f: &Tensor<D>, state: &PlasticState) -> Tensor<D> {
        match self.plasticity {
            Some(_) => hencky(self, f, state, None).1,
            None => self.energy_and_stress(f).1,
        }
    }

    /// `ψ(F)` and `P(F)` of the elastic law (from the virgin state for a plastic material);
    /// `ψ = +∞` and `P = NaN` for the neo-Hookean and Hencky laws when `det F ≤ 0`.
    pub fn energy_and_stress<const D: usize>(&self, f: &Tensor<D>) -> (f64, Tensor<D>) {
        let identity = Tensor::<D>::identity();
        let (lambda, mu) = (self.lambda, self.mu);
        match self.model {
            MaterialModel::LinearElastic => {
                let strain = (f + f.transpose()) * 0.5 - identity;
                let trace = strain.trace();
                let energy = 0.5 * lambda * trace * trace + mu * strain.norm_squared();
                (energy, identity * (lambda * trace) + strain * (2.0 * mu))
            }
            MaterialModel::SaintVenantKirchhoff => {
                let green = (f.transpose() * f - identity) * 0.5;
                let trace = green.trace();
                let energy = 0.5 * lambda * trace * trace + mu * green.norm_squared();
                let second = identity * (lambda * trace) + green * (2.0 * mu);
                (energy, f * second)
            }
            MaterialModel::NeoHookean => {
                let j = determinant(f);
                if j <= 0.0 {
                    return (f64::INFINITY, Tensor::<D>::from_element(f64::NAN));
                }
                let log_j = j.ln();
                let inverse_transpose = cofactor(f) / j;
                let energy = 0.5 * mu * (f.norm_squared() - D as f64) - mu * log_j
                    + 0.5 * lambda * log_j * log_j;
                let stress = (f - inverse_transpose) * mu + inverse_transpose * (lambda * log_j);
                (energy, stress)
            }
            MaterialModel::Hencky => {
                let (energy, stress, _) = hencky(self, f, &PlasticState::default(), None);
                (energy, stress)
            }
        }
    }
}

/// The Hencky response of `material` to `F` from the plastic state `committed`, returned to
/// the yield surface of `law` if there is one: `ψ`, `P = τ F⁻ᵀ` (computed in 3D, `F` embedded in
/// plane strain) and the new state; `ψ = +∞`, `P = NaN` when `det F ≤ 0`.
fn hencky<const D: usize>(
    material: &Material,
    f: &Tensor<D>,
    committed: &PlasticState,
    law: Option<&J2>,
) -> (f64, Tensor<D>, PlasticState) {
    let f3 = embed(f);
    match return_map(material.bulk_modulus(), material.mu, law, &f3, committed) {
        Some(r) => (r.energy, restrict(&r.first_piola), r.state),
        None => (
            f64::INFINITY,
            Tensor::<D>::from_element(f64::NAN),
            *committed,
        ),
    }
}

/// The Cauchy stress `σ = P Fᵀ / J`.
pub fn cauchy_stress<const D: usize>(first_piola: &Tensor<D>, f: &Tensor<D>) -> Tensor<D> {
    first_piola * f.transpose() / determinant(f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn materials() -> [Material; 4] {
        [
            MaterialModel::LinearElastic,
            MaterialModel::SaintVenantKirchhoff,
            MaterialModel::NeoHookean,
            MaterialModel::Hencky,
        ]
        .map(|m| Material::from_young_poisson(m, 2.0e6, 0.3975, 1000.0))
    }

    /// Central differences of `ψ` against `P`, relative to `|P|`.
    fn stress_error<const D: usize>(material: &Material, f: &Tensor<D>) -> f64 {
        let (_, stress) = material.energy_and_stress(f);
        let step = 1e-6;
        let mut error: f64 = 0.0;
        for a in 0..D {
            for b in 0..D {
                let mut plus = *f;
                let mut minus = *f;
                plus[(a, b)] += step;
                minus[(a, b)] -= step;
                let derivative = (material.energy_and_stress(&plus).0
                    - material.energy_and_stress(&minus).0)
                    / (2.0 * step);
                error = error.max((derivative - stress[(a, b)]).abs());
            }
        }
        error / stress.norm().max(material.mu * 1e-3)
    }

    fn deformation<const D: usize>(entries: &[f64]) -> Tensor<D> {
        Tensor::<D>::identity() + Tensor::<D>::from_iterator(entries.iter().copied())
    }

    proptest! {
        #[test]
        fn stress_is_the_derivative_of_the_energy_2d(e in prop::collection::vec(-0.4..0.4f64, 4)) {
            let f = deformation::<2>(&e);
            prop_assume!(determinant(&f) > 0.2);
            for m in materials() {
                prop_assert!(stress_error(&m, &f) < 1e-6, "{:?}: {}", m.model, stress_error(&m, &f));
            }
        }

        #[test]
        fn stress_is_the_derivative_of_the_energy_3d(e in prop::collection::vec(-0.4..0.4f64, 9)) {
            let f = deformation::<3>(&e);
            prop_assume!(determinant(&f) > 0.2);
            for m in materials() {
                prop_assert!(stress_error(&m, &f) < 1e-6, "{:?}: {}", m.model, stress_error(&m, &f));
            }
        }
    }

    #[test]
    fn the_reference_state_is_stress_free_and_the_laws_agree_at_small_strain() {
        let small = deformation::<3>(&[1e-7, 2e-7, 0.0, -1e-7, 3e-7, 1e-7, 0.0, 2e-7, -2e-7]);
        let linear = materials()[0].energy_and_stress(&small).1;
        for m in materials() {
            let (energy, stress) = m.energy_and_stress(&Tensor::<3>::identity());
            assert_eq!(energy, 0.0, "{:?}", m.model);
            assert!(stress.norm() < 1e-9 * m.mu, "{:?}", m.model);
            let other = m.energy_and_stress(&small).1;
            assert!(
                (other - linear).norm() < 1e-5 * linear.norm(),
                "{:?}",
                m.model
            );
        }
    }

    #[test]
    fn neo_hookean_and_hencky_refuse_inverted_elements() {
        let inverted = Tensor::<2>::new(-1.0, 0.0, 0.0, 1.0);
        for m in &materials()[2..] {
            let (energy, stress) = m.energy_and_stress(&inverted);
            assert_eq!(energy, f64::INFINITY);
            assert!(stress[(0, 0)].is_nan());
        }
    }

    #[test]
    fn wave_speed_of_the_oscillating_plate() {
        let m = materials()[0];
        // λ + 2μ = E(1 − ν)/((1 + ν)(1 − 2ν)) for E = 2e6, ν = 0.3975.
        let p_modulus: f64 = 2.0e6 * (1.0 - 0.3975) / ((1.0 + 0.3975) * (1.0 - 2.0 * 0.3975));
        assert!((m.wave_speed() - (p_modulus / 1000.0).sqrt()).abs() < 1e-12);
    }
}
