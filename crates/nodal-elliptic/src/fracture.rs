//! Mode-I stress-intensity factor by the θ method (energy release rate, `docs/theory.md` §7).

use nalgebra::{Matrix2, SMatrix};
use nodal_core::Point;

use crate::{Discretisation, Elasticity, ElasticitySolution, EllipticError, Material};

/// The virtual crack advance `θ(x) = q(|x − x_tip|) e` of the θ method (Destuynder &
/// Djaoua 1981): `e` the unit crack direction at the tip (pointing ahead of the crack),
/// `q = 1` for `r ≤ r_in`, `q = (r_out − r)/(r_out − r_in)` between, `q = 0` for `r ≥ r_out`.
/// Its gradient is analytic: `∇θ = e ⊗ ∇q`, `∇q = −(x − x_tip) / (r (r_out − r_in))` on the
/// ring and zero elsewhere, `div θ = e·∇q`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThetaField {
    tip: Point<2>,
    direction: Point<2>,
    inner: f64,
    outer: f64,
}

impl ThetaField {
    /// The field of the tip `tip`, direction `direction` (normalised here) and radii
    /// `0 ≤ inner < outer`.
    ///
    /// # Errors
    /// [`EllipticError::InvalidParameter`] for a zero or non-finite direction, or radii out of
    /// order.
    pub fn new(
        tip: Point<2>,
        direction: Point<2>,
        inner: f64,
        outer: f64,
    ) -> Result<Self, EllipticError> {
        let norm = direction.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(EllipticError::InvalidParameter {
                what: "the crack direction's length",
                expected: "positive and finite",
                value: norm,
            });
        }
        if !(inner >= 0.0 && outer.is_finite() && outer > inner) {
            return Err(EllipticError::InvalidParameter {
                what: "the outer radius of θ",
                expected: "finite and larger than the inner radius (≥ 0)",
                value: outer,
            });
        }
        Ok(Self {
            tip,
            direction: direction / norm,
            inner,
            outer,
        })
    }

    /// `∇θ(x) = e ⊗ ∇q(x)`, i.e. `(∇θ)_cb = e_c ∂q/∂x_b`.
    pub fn gradient(&self, x: &Point<2>) -> Matrix2<f64> {
        let d = x - self.tip;
        let r = d.norm();
        if r <= self.inner || r >= self.outer {
            return Matrix2::zeros();
        }
        let grad_q = -d / (r * (self.outer - self.inner));
        self.direction * grad_q.transpose()
    }
}

/// The energy release rate by nodal integration of the θ method,
/// `G = Σ_i V_i [σ_i : (∇u_i ∇θ_i) − ½ (σ_i : ε_i) div θ_i]`, where
/// `σ : (∇u ∇θ) = Σ_abc σ_ab (∇u)_ac (∇θ)_cb`, `(∇u)_ac = ∂u_a/∂x_c`, `div θ = tr ∇θ`, and
/// `ε = sym ∇u`. With `θ = q e_1` this is the domain form of Rice's J-integral,
/// `J = ∫ (σ_ab ∂u_a/∂x_1 − W δ_1b) ∂q/∂x_b dΩ`, `W = ½ σ:ε`. Only the nodes of the ring
/// `r_in < r < r_out` contribute; the crack faces inside the ring must be traction-free.
///
/// # Panics
/// If the slices have different lengths.
pub fn energy_release_rate(
    points: &[Point<2>],
    volumes: &[f64],
    displacement_gradient: &[Matrix2<f64>],
    stress: &[Matrix2<f64>],
    theta: &ThetaField,
) -> f64 {
    assert!(
        points.len() == volumes.len()
            && points.len() == displacement_gradient.len()
            && points.len() == stress.len(),
        "energy_release_rate: slices of different lengths"
    );
    (0..points.len())
        .map(|i| {
            let grad_theta = theta.gradient(&points[i]);
            if grad_theta == Matrix2::zeros() {
                return 0.0;
            }
            let (s, g) = (&stress[i], &displacement_gradient[i]);
            let strain = (g + g.transpose()) * 0.5;
            let work = s.dot(&(g * grad_theta));
            volumes[i] * (work - 0.5 * s.dot(&strain) * grad_theta.trace())
        })
        .sum()
}

/// `E' = E` (plane stress) or `E / (1 − ν²)` (plane strain), the modulus of `G = K_I² / E'`.
///
/// # Errors
/// [`EllipticError::InvalidParameter`] for the 3D model (its `K` needs the tip's constraint).
pub fn effective_modulus(material: &Material) -> Result<f64, EllipticError> {
    let (e, nu) = (material.young, material.poisson);
    match material.model {
        Elasticity::PlaneStress => Ok(e),
        Elasticity::PlaneStrain => Ok(e / (1.0 - nu * nu)),
        Elasticity::ThreeD => Err(EllipticError::InvalidParameter {
            what: "the dimension of the stress-intensity factor",
            expected: "2 (plane strain or plane stress)",
            value: 3.0,
        }),
    }
}

/// `K_I = sign(G) sqrt(E' |G|)`: `sqrt(E' G)` for the usual `G ≥ 0`, and a negative value (not
/// NaN) when the computed `G` is negative, so a wrong crack direction shows.
pub fn stress_intensity(modulus: f64, energy_release_rate: f64) -> f64 {
    energy_release_rate.signum() * (modulus * energy_release_rate.abs()).sqrt()
}

/// What the θ method gives at one crack tip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrackTip {
    /// `G` by [`energy_release_rate`].
    pub energy_release_rate: f64,
    /// `K_I` by [`stress_intensity`] with the modulus `E'` of [`effective_modulus`].
    pub stress_intensity: f64,
}

/// `G` and `K_I = sign(G) sqrt(E' |G|)` of the tip of `theta` from a solved 2D elasticity
/// problem of `material` on `disc`: [`energy_release_rate`] over the nodes and volumes of
/// `disc` with the solution's displacement gradients and stresses (`docs/theory.md` §7).
///
/// # Errors
/// [`EllipticError::InvalidParameter`] for the 3D model ([`effective_modulus`]),
/// [`EllipticError::ModelDimension`] for a discretisation that is not 2D.
pub fn crack_tip<const D: usize>(
    disc: &Discretisation<'_, D>,
    material: &Material,
    solution: &ElasticitySolution<D>,
    theta: &ThetaField,
) -> Result<CrackTip, EllipticError> {
    let modulus = effective_modulus(material)?;
    if D != 2 {
        return Err(EllipticError::ModelDimension {
            model: "stress-intensity",
            needed: 2,
            dimension: D,
        });
    }
    let planar = |m: &SMatrix<f64, D, D>| Matrix2::from_fn(|r, c| m[(r, c)]);
    let points: Vec<Point<2>> = disc
        .points
        .iter()
        .map(|p| Point::from([p[0], p[1]]))
        .collect();
    let grads: Vec<Matrix2<f64>> = solution.displacement_gradient.iter().map(planar).collect();
    let stress: Vec<Matrix2<f64>> = solution.stress.iter().map(planar).collect();
    let g = energy_release_rate(&points, disc.volumes, &grads, &stress, theta);
    Ok(CrackTip {
        energy_release_rate: g,
        stress_intensity: stress_intensity(modulus, g),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Williams' mode-I near-tip displacement (crack along `x < 0`, tip at the origin) and its
    /// gradient by central differences: `u_x = K/(2μ) √(r/2π) cos(θ/2)(κ − 1 + 2 sin²(θ/2))`,
    /// `u_y = K/(2μ) √(r/2π) sin(θ/2)(κ + 1 − 2 cos²(θ/2))`.
    fn williams(k: f64, mu: f64, kappa: f64, x: &Point<2>) -> Point<2> {
        let (r, t) = (x.norm(), x[1].atan2(x[0]));
        let a = k / (2.0 * mu) * (r / (2.0 * PI)).sqrt();
        let (s, c) = ((0.5 * t).sin(), (0.5 * t).cos());
        Point::from([
            a * c * (kappa - 1.0 + 2.0 * s * s),
            a * s * (kappa + 1.0 - 2.0 * c * c),
        ])
    }

    fn gradient(k: f64, mu: f64, kappa: f64, x: &Point<2>, step: f64) -> Matrix2<f64> {
        let mut g = Matrix2::zeros();
        for c in 0..2 {
            let mut e = Point::zeros();
            e[c] = step;
            let d = (williams(k, mu, kappa, &(x + e)) - williams(k, mu, kappa, &(x - e)))
                / (2.0 * step);
            g.set_column(c, &d);
        }
        g
    }

    /// G of the exact field on a cell-centred lattice of step `h` (volumes `h²`).
    fn g_of(material: &Material, h: f64, inner: f64, outer: f64, direction: f64) -> f64 {
        let (_, mu) = material.lame();
        let nu = material.poisson;
        let kappa = match material.model {
            Elasticity::PlaneStrain => 3.0 - 4.0 * nu,
            _ => (3.0 - nu) / (1.0 + nu),
        };
        let n = (2.0 * outer / h).ceil() as i64;
        let points: Vec<Point<2>> = (-n..n)
            .flat_map(|a| {
                (-n..n).map(move |b| Point::from([(a as f64 + 0.5) * h, (b as f64 + 0.5) * h]))
            })
            .collect();
        let grads: Vec<Matrix2<f64>> = points
            .iter()
            .map(|x| gradient(1.0, mu, kappa, x, 1e-3 * h))
            .collect();
        let stress: Vec<Matrix2<f64>> = grads
            .iter()
            .map(|g| material.stress(&((g + g.transpose()) * 0.5)))
            .collect();
        let volumes = vec![h * h; points.len()];
        let theta =
            ThetaField::new(Point::zeros(), Point::from([direction, 0.0]), inner, outer).unwrap();
        energy_release_rate(&points, &volumes, &grads, &stress, &theta)
    }

    #[test]
    fn williams_field_gives_k_squared_over_e_prime() {
        for model in [Elasticity::PlaneStrain, Elasticity::PlaneStress] {
            let material = Material {
                young: 2.0,
                poisson: 0.3,
                model,
            };
            let expected = 1.0 / effective_modulus(&material).unwrap();
            for (inner, outer) in [(0.05, 0.2), (0.1, 0.4), (0.0, 0.3)] {
                let g = g_of(&material, 0.005, inner, outer, 1.0);
                assert!(
                    (g / expected - 1.0).abs() < 0.01,
                    "{model:?} {inner} {outer}: {g} vs {expected}"
                );
                let k = stress_intensity(effective_modulus(&material).unwrap(), g);
                assert!((k - 1.0).abs() < 0.005);
            }
            // θ pointing back into the crack gives −G.
            assert!(g_of(&material, 0.005, 0.05, 0.2, -1.0) < 0.0);
        }
    }
}
