//! J2 plasticity at finite strain: the multiplicative split `F = Fᵉ Fᵖ`, a Hencky elastic law
//! on the logarithmic elastic strain, von Mises yield with isotropic hardening and the radial
//! return of Simo (1992) (`docs/theory.md` §6, "J2 plasticity at finite strain").
//!
//! The plastic state of a particle is `Cᵖ⁻¹ = (Fᵖᵀ Fᵖ)⁻¹` and the equivalent plastic strain
//! `ε̄ᵖ`. Given `F`, the elastic left Cauchy–Green tensor of the trial state is
//! `bᵉ = F Cᵖ⁻¹ Fᵀ = Σ_A λ_A² n_A ⊗ n_A`, with logarithmic strains `ε_A = ln λ_A`, volumetric
//! `θ = Σ_A ε_A = ln J` and deviatoric `e_A = ε_A − θ/3`. The Kirchhoff stress is coaxial,
//! `τ = Σ_A (K θ + 2μ e_A) n_A ⊗ n_A`, from the energy `ψ = K θ²/2 + μ |e|²`. The yield function
//! is `f = 2μ |e| − √(2/3) σ_y(ε̄ᵖ)`; when the trial `f > 0`, the return solves
//! `2μ |e^tr| − 2μ Δγ − √(2/3) σ_y(ε̄ᵖ + √(2/3) Δγ) = 0` for `Δγ`, scales `e` by
//! `1 − Δγ/|e^tr|`, adds `√(2/3) Δγ` to `ε̄ᵖ`, and gives back `Cᵖ⁻¹ = F⁻¹ bᵉ F⁻ᵀ`. The return
//! keeps `θ`, so `det Fᵖ = 1` (plastic flow preserves volume), and it is a closest-point
//! projection in the logarithmic strain, so it is exact for proportional paths.
//!
//! The plastic work per unit reference volume is what the stress power put in beyond the
//! elastic energy, by the trapezoidal rule over each step that yields:
//! `Δw_p = ½ (P_n + P_{n+1}) : (F_{n+1} − F_n) − (ψ_{n+1} − ψ_n)`. That is the work the
//! explicit integrator's forces actually do (they are linear in `P`), so the energy balance
//! `K + U + W_p − W` closes to the integrator's accuracy however large the step's strain
//! increment; the return's own dissipation `ψ^tr − ψ_{n+1}` would exceed it by
//! `½ ΔF : (Cᵉ − Cᵉᵖ) : ΔF` per step.

use nalgebra::{SymmetricEigen, Vector3};

use crate::tensor::{determinant, Tensor};

/// `√(2/3)`.
const ROOT_TWO_THIRDS: f64 = 0.816_496_580_927_726;

/// Isotropic hardening: the flow stress `σ_y(ε̄ᵖ)` as a function of the equivalent plastic
/// strain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hardening {
    /// `σ_y = σ_y0 + H ε̄ᵖ`.
    Linear {
        /// `H` (pressure units).
        modulus: f64,
    },
    /// `σ_y = σ_y0 + H ε̄ᵖ + (σ_∞ − σ_y0)(1 − e^{−δ ε̄ᵖ})` (the saturation law of Simo's necking
    /// bar).
    Saturation {
        /// `H` (pressure units).
        modulus: f64,
        /// `σ_∞` (pressure units).
        saturation: f64,
        /// `δ` (dimensionless).
        exponent: f64,
    },
}

/// Von Mises yield with isotropic [`Hardening`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct J2 {
    /// The initial yield stress `σ_y0`.
    pub yield_stress: f64,
    /// How the flow stress grows with `ε̄ᵖ`.
    pub hardening: Hardening,
}

impl J2 {
    /// `σ_y(ε̄ᵖ)`.
    pub fn flow_stress(&self, plastic_strain: f64) -> f64 {
        let e = plastic_strain;
        match self.hardening {
            Hardening::Linear { modulus } => self.yield_stress + modulus * e,
            Hardening::Saturation {
                modulus,
                saturation,
                exponent,
            } => {
                self.yield_stress
                    + modulus * e
                    + (saturation - self.yield_stress) * (1.0 - (-exponent * e).exp())
            }
        }
    }

    /// `dσ_y/dε̄ᵖ`.
    pub fn hardening_slope(&self, plastic_strain: f64) -> f64 {
        match self.hardening {
            Hardening::Linear { modulus } => modulus,
            Hardening::Saturation {
                modulus,
                saturation,
                exponent,
            } => {
                modulus
                    + (saturation - self.yield_stress)
                        * exponent
                        * (-exponent * plastic_strain).exp()
            }
        }
    }

    /// The plastic multiplier `Δγ ≥ 0` of a trial deviatoric stress norm `|s^tr|` from
    /// `ε̄ᵖ`, by Newton's method on the consistency condition (one iteration for linear
    /// hardening); 0 when the trial state does not yield.
    fn multiplier(&self, trial: f64, shear: f64, plastic_strain: f64) -> f64 {
        let residual = |g: f64| {
            trial
                - 2.0 * shear * g
                - ROOT_TWO_THIRDS * self.flow_stress(plastic_strain + ROOT_TWO_THIRDS * g)
        };
        if residual(0.0) <= 0.0 {
            return 0.0;
        }
        let mut gamma = 0.0;
        for _ in 0..NEWTON_ITERATIONS {
            let r = residual(gamma);
            let slope = 2.0 * shear
                + 2.0 / 3.0 * self.hardening_slope(plastic_strain + ROOT_TWO_THIRDS * gamma);
            gamma += r / slope;
            if r.abs() <= 1e-14 * trial {
                break;
            }
        }
        gamma
    }
}

/// Newton iterations of the return, at most (the saturation law converges in a handful).
const NEWTON_ITERATIONS: usize = 30;

/// The plastic state of a particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlasticState {
    /// `Cᵖ⁻¹ = (Fᵖᵀ Fᵖ)⁻¹`, symmetric with determinant 1.
    pub inverse_plastic_metric: Tensor<3>,
    /// The equivalent plastic strain `ε̄ᵖ`.
    pub plastic_strain: f64,
    /// The plastic work per unit reference volume `w_p`, summed over the steps that yield.
    pub plastic_work: f64,
    /// `F` of the evaluation that made this state (in 3D).
    pub deformation: Tensor<3>,
    /// `P`, the first Piola–Kirchhoff stress of that evaluation.
    pub stress: Tensor<3>,
    /// `ψ` of that evaluation.
    pub energy: f64,
}

impl Default for PlasticState {
    /// The virgin state: `Cᵖ⁻¹ = I`, no plastic strain.
    fn default() -> Self {
        Self {
            inverse_plastic_metric: Tensor::<3>::identity(),
            plastic_strain: 0.0,
            plastic_work: 0.0,
            deformation: Tensor::<3>::identity(),
            stress: Tensor::<3>::zeros(),
            energy: 0.0,
        }
    }
}

/// The indices of the six independent components of a symmetric 3 × 3 tensor.
const SYMMETRIC: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

impl PlasticState {
    /// The number of values [`push_values`](Self::push_values) writes.
    pub const VALUES: usize = 27;

    /// Appends the state as [`VALUES`](Self::VALUES) numbers (for checkpoints).
    pub fn push_values(&self, values: &mut Vec<f64>) {
        values.extend(SYMMETRIC.iter().map(|&ab| self.inverse_plastic_metric[ab]));
        values.extend([self.plastic_strain, self.plastic_work, self.energy]);
        values.extend(self.deformation.iter());
        values.extend(self.stress.iter());
    }

    /// The state of [`push_values`](Self::push_values).
    ///
    /// # Panics
    /// If `values` does not hold [`VALUES`](Self::VALUES) numbers.
    pub fn from_values(values: &[f64]) -> Self {
        assert_eq!(values.len(), Self::VALUES, "plastic state values");
        let mut metric = Tensor::<3>::zeros();
        for (k, &(a, b)) in SYMMETRIC.iter().enumerate() {
            metric[(a, b)] = values[k];
            metric[(b, a)] = values[k];
        }
        Self {
            inverse_plastic_metric: metric,
            plastic_strain: values[6],
            plastic_work: values[7],
            energy: values[8],
            deformation: Tensor::<3>::from_column_slice(&values[9..18]),
            stress: Tensor::<3>::from_column_slice(&values[18..27]),
        }
    }
}

/// The response of the return map at one `F`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Response {
    /// `ψ`, the elastic energy per unit reference volume.
    pub energy: f64,
    /// The Kirchhoff stress `τ = J σ`.
    pub kirchhoff: Tensor<3>,
    /// The first Piola–Kirchhoff stress `P = τ F⁻ᵀ`.
    pub first_piola: Tensor<3>,
    /// The state after the return.
    pub state: PlasticState,
}

/// The Hencky elastic response to `F` from the plastic state `committed`, returned to the yield
/// surface of `yield_law` when there is one and the trial state lies outside it. `None` when
/// `det F ≤ 0` (an inverted particle).
pub fn return_map(
    bulk: f64,
    shear: f64,
    yield_law: Option<&J2>,
    f: &Tensor<3>,
    committed: &PlasticState,
) -> Option<Response> {
    if determinant(f) <= 0.0 {
        return None;
    }
    let inverse = f.try_inverse()?;
    let trial = f * committed.inverse_plastic_metric * f.transpose();
    let (eigenvalues, vectors) = principal(&trial);
    if eigenvalues.iter().any(|&l| l <= 0.0) {
        return None;
    }
    let strain: Vector3<f64> = eigenvalues.map(|l| 0.5 * l.ln());
    let volumetric = strain.sum();
    let mut deviator = strain.add_scalar(-volumetric / 3.0);
    let trial_norm = 2.0 * shear * deviator.norm();
    let mut state = *committed;
    let gamma = yield_law.map_or(0.0, |law| {
        law.multiplier(trial_norm, shear, committed.plastic_strain)
    });
    if gamma > 0.0 {
        deviator *= 1.0 - 2.0 * shear * gamma / trial_norm;
        state.plastic_strain += ROOT_TWO_THIRDS * gamma;
    }
    let energy = 0.5 * bulk * volumetric * volumetric + shear * deviator.norm_squared();
    let principal = deviator.map(|e| bulk * volumetric + 2.0 * shear * e);
    let kirchhoff = vectors * Tensor::<3>::from_diagonal(&principal) * vectors.transpose();
    let first_piola = kirchhoff * inverse.transpose();
    if gamma > 0.0 {
        let stretch = (deviator.add_scalar(volumetric / 3.0) * 2.0).map(f64::exp);
        let elastic = vectors * Tensor::<3>::from_diagonal(&stretch) * vectors.transpose();
        let metric = inverse * elastic * inverse.transpose();
        state.inverse_plastic_metric = (metric + metric.transpose()) * 0.5;
        let power = (committed.stress + first_piola).dot(&(f - committed.deformation));
        state.plastic_work += 0.5 * power - (energy - committed.energy);
    }
    state.deformation = *f;
    state.stress = first_piola;
    state.energy = energy;
    Some(Response {
        energy,
        kirchhoff,
        first_piola,
        state,
    })
}

/// The eigenvalues and eigenvectors (columns) of the symmetric `b`: in closed form when `b` is
/// block diagonal with the `z` axis apart (plane strain: `F` in the plane, so `bᵉ` too), else
/// by nalgebra's symmetric eigen-decomposition.
fn principal(b: &Tensor<3>) -> (Vector3<f64>, Tensor<3>) {
    if b[(0, 2)] != 0.0 || b[(1, 2)] != 0.0 || b[(2, 0)] != 0.0 || b[(2, 1)] != 0.0 {
        let eigen = SymmetricEigen::new(*b);
        return (eigen.eigenvalues, eigen.eigenvectors);
    }
    let (a, c, d) = (b[(0, 0)], 0.5 * (b[(0, 1)] + b[(1, 0)]), b[(1, 1)]);
    let mean = 0.5 * (a + d);
    let radius = (0.5 * (a - d)).hypot(c);
    let angle = 0.5 * c.atan2(0.5 * (a - d));
    let (sin, cos) = angle.sin_cos();
    let vectors = Tensor::<3>::new(cos, -sin, 0.0, sin, cos, 0.0, 0.0, 0.0, 1.0);
    (
        Vector3::new(mean + radius, mean - radius, b[(2, 2)]),
        vectors,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Copper of the Taylor bar: E = 117 GPa, ν = 0.35, σ_y0 = 400 MPa, H = 100 MPa.
    const YOUNG: f64 = 117e9;
    const POISSON: f64 = 0.35;
    const LAW: J2 = J2 {
        yield_stress: 400e6,
        hardening: Hardening::Linear { modulus: 100e6 },
    };

    fn moduli() -> (f64, f64) {
        (
            YOUNG / (3.0 * (1.0 - 2.0 * POISSON)),
            YOUNG / (2.0 * (1.0 + POISSON)),
        )
    }

    fn rotation(angle: f64, axis: [f64; 3]) -> Tensor<3> {
        let axis = nalgebra::Unit::new_normalize(Vector3::from(axis));
        *nalgebra::Rotation3::from_axis_angle(&axis, angle).matrix()
    }

    /// `f = |dev τ| − √(2/3) σ_y(ε̄ᵖ)` of a response.
    fn yield_function(law: &J2, response: &Response) -> f64 {
        let tau = response.kirchhoff;
        let deviator = tau - Tensor::<3>::identity() * (tau.trace() / 3.0);
        deviator.norm() - ROOT_TWO_THIRDS * law.flow_stress(response.state.plastic_strain)
    }

    #[test]
    fn a_uniaxial_stretch_in_one_step_gives_the_one_dimensional_solution() {
        // Uniaxial Kirchhoff stress τ along x, axial log strain ε = ln a: elastic τ/E plus plastic
        // ε̄ᵖ, so τ = σ_y0 + H ε̄ᵖ with ε̄ᵖ = (E ε − σ_y0)/(E + H); the lateral log strain is
        // −ν τ/E − ε̄ᵖ/2 (plastic flow keeps the volume).
        let (bulk, shear) = moduli();
        let axial: f64 = 0.1;
        let modulus = 100e6;
        let plastic = (YOUNG * axial - LAW.yield_stress) / (YOUNG + modulus);
        let tau = LAW.yield_stress + modulus * plastic;
        let lateral = -POISSON * tau / YOUNG - 0.5 * plastic;
        let f =
            Tensor::<3>::from_diagonal(&Vector3::new(axial.exp(), lateral.exp(), lateral.exp()));
        let r = return_map(bulk, shear, Some(&LAW), &f, &PlasticState::default()).unwrap();
        assert!(
            (r.state.plastic_strain - plastic).abs() < 1e-12,
            "{}",
            r.state.plastic_strain
        );
        assert!((r.kirchhoff[(0, 0)] - tau).abs() < 1e-9 * tau);
        for a in 1..3 {
            assert!(
                r.kirchhoff[(a, a)].abs() < 1e-9 * tau,
                "{}",
                r.kirchhoff[(a, a)]
            );
        }
        assert!(yield_function(&LAW, &r).abs() < 1e-9 * tau);
    }

    #[test]
    fn the_plastic_work_of_a_uniaxial_path_is_the_area_under_the_flow_stress() {
        // In uniaxial stress, w_p = ∫ σ_y dε̄ᵖ = σ_y0 ε̄ᵖ + H (ε̄ᵖ)²/2 (Kirchhoff stress, log
        // strain, per unit reference volume). 400 steps to an axial log strain of 0.2.
        let (bulk, shear) = moduli();
        let modulus = 100e6;
        let mut state = PlasticState::default();
        for step in 1..=400 {
            let axial = 0.2 * step as f64 / 400.0;
            let plastic = ((YOUNG * axial - LAW.yield_stress) / (YOUNG + modulus)).max(0.0);
            let tau = (LAW.yield_stress + modulus * plastic).min(YOUNG * axial);
            let lateral = -POISSON * tau / YOUNG - 0.5 * plastic;
            let f = Tensor::<3>::from_diagonal(&Vector3::new(
                axial.exp(),
                lateral.exp(),
                lateral.exp(),
            ));
            state = return_map(bulk, shear, Some(&LAW), &f, &state)
                .unwrap()
                .state;
        }
        let e = state.plastic_strain;
        let expected = LAW.yield_stress * e + 0.5 * 100e6 * e * e;
        assert!(
            (state.plastic_work - expected).abs() < 1e-3 * expected,
            "{} against {expected}",
            state.plastic_work
        );
    }

    #[test]
    fn a_pure_shear_in_one_step_yields_at_the_von_mises_shear_stress() {
        // F = diag(e^γ, e^−γ, 1): |e^tr| = √2 γ, Δγ = (2√2 μ γ − √(2/3) σ_y0)/(2μ + 2H/3),
        // ε̄ᵖ = √(2/3) Δγ, and the shear stress (τ_xx − τ_yy)/2 = σ_y(ε̄ᵖ)/√3.
        let (bulk, shear) = moduli();
        let gamma: f64 = 0.05;
        let modulus = 100e6;
        let multiplier = (2.0 * 2f64.sqrt() * shear * gamma - ROOT_TWO_THIRDS * LAW.yield_stress)
            / (2.0 * shear + 2.0 / 3.0 * modulus);
        let plastic = ROOT_TWO_THIRDS * multiplier;
        let f = Tensor::<3>::from_diagonal(&Vector3::new(gamma.exp(), (-gamma).exp(), 1.0));
        let r = return_map(bulk, shear, Some(&LAW), &f, &PlasticState::default()).unwrap();
        assert!((r.state.plastic_strain - plastic).abs() < 1e-12);
        let shear_stress = 0.5 * (r.kirchhoff[(0, 0)] - r.kirchhoff[(1, 1)]);
        let expected = LAW.flow_stress(plastic) / 3f64.sqrt();
        assert!((shear_stress - expected).abs() < 1e-9 * expected);
        assert!(r.kirchhoff.trace().abs() < 1e-6 * expected);
        assert!(r.kirchhoff[(2, 2)].abs() < 1e-6 * expected);
    }

    /// A path of 40 increments of simple shear, stretch and rotation from the virgin state.
    fn path(step: usize) -> Tensor<3> {
        let s = step as f64 / 40.0;
        let mut f = Tensor::<3>::identity();
        f[(0, 1)] = 0.8 * s;
        f[(2, 2)] = 1.0 + 0.3 * s;
        f[(1, 1)] = 1.0 - 0.1 * s;
        rotation(0.7 * s, [1.0, 2.0, 0.5]) * f
    }

    #[test]
    fn along_a_path_the_state_stays_on_the_yield_surface_and_keeps_its_volume() {
        let (bulk, shear) = moduli();
        let saturation = J2 {
            yield_stress: 0.45e9,
            hardening: Hardening::Saturation {
                modulus: 0.12924e9,
                saturation: 0.715e9,
                exponent: 16.93,
            },
        };
        for law in [LAW, saturation] {
            let mut state = PlasticState::default();
            for step in 1..=40 {
                let r = return_map(bulk, shear, Some(&law), &path(step), &state).unwrap();
                assert!(r.state.plastic_strain >= state.plastic_strain);
                assert!(r.state.plastic_work >= state.plastic_work);
                state = r.state;
                let f = yield_function(&law, &r);
                assert!(f <= 1e-9 * law.yield_stress, "step {step}: f = {f}");
                let det = state.inverse_plastic_metric.determinant();
                assert!((det - 1.0).abs() < 1e-12, "step {step}: det Cᵖ⁻¹ = {det}");
            }
            assert!(state.plastic_strain > 0.3, "{}", state.plastic_strain);
        }
    }

    #[test]
    fn a_superposed_rotation_rotates_the_stress_and_leaves_the_state() {
        let (bulk, shear) = moduli();
        let q = rotation(1.1, [0.3, -1.0, 2.0]);
        let (mut state, mut rotated) = (PlasticState::default(), PlasticState::default());
        for step in 1..=40 {
            let f = path(step);
            let r = return_map(bulk, shear, Some(&LAW), &f, &state).unwrap();
            let s = return_map(bulk, shear, Some(&LAW), &(q * f), &rotated).unwrap();
            let expected = q * r.kirchhoff * q.transpose();
            assert!((s.kirchhoff - expected).norm() < 1e-9 * r.kirchhoff.norm());
            assert!((s.state.plastic_strain - r.state.plastic_strain).abs() < 1e-12);
            let metric = s.state.inverse_plastic_metric - r.state.inverse_plastic_metric;
            assert!(metric.norm() < 1e-10);
            (state, rotated) = (r.state, s.state);
        }
    }

    #[test]
    fn below_yield_the_response_is_hyperelastic_and_leaves_the_state() {
        let (bulk, shear) = moduli();
        let mut f = Tensor::<3>::identity();
        f[(0, 1)] = 1e-3;
        f[(2, 2)] = 1.0 + 5e-4;
        let f = rotation(0.4, [1.0, 0.0, 1.0]) * f;
        let state = PlasticState::default();
        let r = return_map(bulk, shear, Some(&LAW), &f, &state).unwrap();
        assert_eq!(r.state.inverse_plastic_metric, state.inverse_plastic_metric);
        assert_eq!(r.state.plastic_strain, 0.0);
        assert_eq!(r.state.plastic_work, 0.0);
        // P = τ F⁻ᵀ is ∂ψ/∂F: central differences.
        let p = r.kirchhoff * f.try_inverse().unwrap().transpose();
        let step = 1e-7;
        for a in 0..3 {
            for b in 0..3 {
                let (mut plus, mut minus) = (f, f);
                plus[(a, b)] += step;
                minus[(a, b)] -= step;
                let energy =
                    |g: &Tensor<3>| return_map(bulk, shear, None, g, &state).unwrap().energy;
                let derivative = (energy(&plus) - energy(&minus)) / (2.0 * step);
                assert!((derivative - p[(a, b)]).abs() < 1e-6 * p.norm(), "{a}{b}");
            }
        }
    }

    #[test]
    fn the_plane_strain_decomposition_agrees_with_the_general_one() {
        let (bulk, shear) = moduli();
        let mut state = PlasticState::default();
        for step in 1..=20 {
            let s = step as f64 / 20.0;
            let f = Tensor::<3>::new(
                1.0 + 0.2 * s,
                0.5 * s,
                0.0,
                -0.1 * s,
                1.0 - 0.15 * s,
                0.0,
                0.0,
                0.0,
                1.0,
            );
            let fast = return_map(bulk, shear, Some(&LAW), &f, &state).unwrap();
            let trial = f * state.inverse_plastic_metric * f.transpose();
            let (values, vectors) = principal(&trial);
            let rebuilt = vectors * Tensor::<3>::from_diagonal(&values) * vectors.transpose();
            assert!(
                (rebuilt - trial).norm() < 1e-14 * trial.norm(),
                "step {step}"
            );
            let eigen = SymmetricEigen::new(trial);
            let mut sorted = eigen.eigenvalues.as_slice().to_vec();
            let mut ours = values.as_slice().to_vec();
            sorted.sort_by(f64::total_cmp);
            ours.sort_by(f64::total_cmp);
            for (x, y) in sorted.iter().zip(&ours) {
                assert!((x - y).abs() < 1e-14 * x.abs());
            }
            state = fast.state;
        }
        assert!(state.plastic_strain > 0.1);
    }

    #[test]
    fn an_inverted_particle_has_no_response() {
        let f = Tensor::<3>::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0));
        let (bulk, shear) = moduli();
        assert!(return_map(bulk, shear, Some(&LAW), &f, &PlasticState::default()).is_none());
    }

    #[test]
    fn the_state_survives_its_values() {
        let (bulk, shear) = moduli();
        let state = return_map(bulk, shear, Some(&LAW), &path(20), &PlasticState::default())
            .unwrap()
            .state;
        let mut values = Vec::new();
        state.push_values(&mut values);
        assert_eq!(values.len(), PlasticState::VALUES);
        assert_eq!(PlasticState::from_values(&values), state);
    }
}
