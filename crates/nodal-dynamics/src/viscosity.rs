//! [`ArtificialViscosity`]: the Monaghan–Gingold artificial viscosity (Monaghan & Gingold,
//! J. Comput. Phys. 52, 1983), a pair force that damps the relative motion of approaching
//! particles (shocks, impacts, particle noise).
//!
//! For a pair `(i, j)` with `x_ij = x_i − x_j`, `v_ij = v_i − v_j`, spacing `h`:
//!
//! `μ_ij = h v_ij·x_ij / (|x_ij|² + 0.01 h²)`,
//! `Π_ij = (−α c̄ μ_ij + β μ_ij²) / ρ̄_ij` when `v_ij·x_ij < 0` (approaching), 0 otherwise,
//! `f_i = −Σ_j m_i m_j Π_ij ∇_i W(x_ij)`,
//!
//! with `c̄_ij = (c_i + c_j)/2` the mean dilatational wave speed of the particles' materials,
//! `ρ̄_ij = (ρ_i + ρ_j)/2`, `ρ_i = ρ₀_i / det F_i` the current densities. The pairs are the stencils of the reference
//! configuration (fixed, as those of the hourglass control) and `∇W` is evaluated at the
//! current positions: pairs that separate beyond the support stop interacting, particles that
//! come close without being reference neighbours do not (contact handles those).
//!
//! `Π_ij = Π_ji` and `∇_i W(x_ij) = −∇_j W(x_ji)`, so `Σ_i f_i = 0`; the power
//! `Σ_i f_i·v_i = −½ Σ_i Σ_j m_i m_j Π_ij W'(r_ij) (v_ij·x_ij)/r_ij ≤ 0` (`Π_ij ≥ 0` and
//! `W' ≤ 0`, each term non-zero only when `v_ij·x_ij < 0`): the force only dissipates, and it
//! vanishes for every rigid motion (`v_ij·x_ij = 0` for a rotation `v = ω × x`). It does not
//! derive from the stored energy: [`Simulation`](crate::Simulation) counts its work with the
//! external work. Each particle sums its own pairs (a gather): parallel results equal serial
//! ones bit for bit.

use rayon::prelude::*;

use nodal_core::kernel::Kernel;
use nodal_core::neighbours::Neighbours;
use nodal_core::Point;

use crate::materials::Materials;

use crate::material::Tensor;
use crate::tensor::determinant;

/// The coefficients `α` (linear, bulk viscosity) and `β` (quadratic, against
/// interpenetration) of `Π_ij`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViscosityCoefficients {
    /// `α`.
    pub alpha: f64,
    /// `β`.
    pub beta: f64,
}

impl ViscosityCoefficients {
    /// `ρ̄_ij Π_ij = −α c̄ μ_ij + β μ_ij²` of a pair with `v_ij·x_ij = approach`,
    /// `|x_ij|² = distance_squared`, spacing `h` and wave speed `c̄` (zero unless `approach < 0`).
    pub fn pair(&self, approach: f64, distance_squared: f64, h: f64, wave_speed: f64) -> f64 {
        if approach >= 0.0 {
            return 0.0;
        }
        let mu = h * approach / (distance_squared + 0.01 * h * h);
        -self.alpha * wave_speed * mu + self.beta * mu * mu
    }
}

/// The artificial viscosity of a body: its coefficients, pairs, kernel and the last forces.
#[derive(Clone, Debug)]
pub struct ArtificialViscosity<const D: usize> {
    /// `α`, `β`.
    pub coefficients: ViscosityCoefficients,
    /// The pairs `(i, j)` (symmetric).
    pairs: Neighbours,
    /// `W`, whose gradient the force uses.
    kernel: Kernel<D>,
    /// `h` of `μ_ij`.
    spacing: f64,
    /// `c_i`, the dilatational wave speed of each particle's material.
    wave_speeds: Vec<f64>,
    /// `ρ₀_i`.
    densities: Vec<f64>,
    /// `f_i` of the last evaluation.
    pub force: Vec<Point<D>>,
}

impl<const D: usize> ArtificialViscosity<D> {
    /// The viscosity on the symmetric `pairs`, with kernel `W` and spacing `h`, on particles of
    /// `materials` (wave speeds `c_i`, reference densities `ρ₀_i`).
    ///
    /// # Panics
    /// If `materials` does not have one entry per node of `pairs`.
    pub fn new(
        coefficients: ViscosityCoefficients,
        pairs: Neighbours,
        kernel: Kernel<D>,
        spacing: f64,
        materials: &Materials,
    ) -> Self {
        let n = pairs.node_count();
        assert_eq!(materials.len(), n, "one material per particle");
        Self {
            coefficients,
            pairs,
            kernel,
            spacing,
            wave_speeds: (0..n).map(|i| materials.at(i).wave_speed()).collect(),
            densities: (0..n).map(|i| materials.at(i).density).collect(),
            force: vec![Point::<D>::zeros(); n],
        }
    }

    /// `f_i = −Σ_j m_i m_j Π_ij ∇_i W(x_ij)` at positions `x`, velocities `v`, masses `m_i` and
    /// deformation gradients `F_i` (densities `ρ₀_i / det F_i`).
    pub fn evaluate(
        &mut self,
        x: &[Point<D>],
        v: &[Point<D>],
        masses: &[f64],
        deformation: &[Tensor<D>],
    ) {
        let Self {
            coefficients,
            pairs,
            kernel,
            spacing,
            wave_speeds,
            densities,
            force,
        } = self;
        let rho = |i: usize| densities[i] / determinant(&deformation[i]);
        force.par_iter_mut().enumerate().for_each(|(i, f)| {
            let rho_i = rho(i);
            *f = Point::<D>::zeros();
            for &j in pairs.neighbours(i) {
                let j = j as usize;
                let (xij, vij) = (x[i] - x[j], v[i] - v[j]);
                let mean = 0.5 * (rho_i + rho(j));
                let wave_speed = 0.5 * (wave_speeds[i] + wave_speeds[j]);
                let pi = coefficients.pair(vij.dot(&xij), xij.norm_squared(), *spacing, wave_speed)
                    / mean;
                if pi != 0.0 {
                    *f -= kernel.gradient(&xij) * (masses[i] * masses[j] * pi);
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Material, MaterialModel};
    use nodal_core::kernel::KernelKind;
    use nodal_core::neighbours::{find_neighbours, SearchMethod};

    const H: f64 = 0.25;

    /// A lattice of `n^D` particles at spacing `h = 0.25` (exact binary coordinates), moved by
    /// `jitter` times a pseudo-random offset, with its viscosity (`α = 1`, `β = 2`).
    fn cloud<const D: usize>(n: usize, jitter: f64) -> (Vec<Point<D>>, ArtificialViscosity<D>) {
        let points: Vec<Point<D>> = (0..n.pow(D as u32))
            .map(|k| {
                Point::<D>::from_fn(|c, _| {
                    let index = (k / n.pow(c as u32)) % n;
                    H * (index as f64 + jitter * (random(k * D + c) - 0.5))
                })
            })
            .collect();
        let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 2.6 * H).unwrap();
        let pairs =
            find_neighbours(&points, kernel.support(), SearchMethod::CellList, true).unwrap();
        let coefficients = ViscosityCoefficients {
            alpha: 1.0,
            beta: 2.0,
        };
        // c = √((λ + 2μ)/ρ₀) = 50 exactly, ρ₀ = 1000.
        let material = Material {
            model: MaterialModel::LinearElastic,
            lambda: 0.0,
            mu: 1.25e6,
            density: 1000.0,
            plasticity: None,
        };
        let materials = Materials::uniform(material, points.len());
        let viscosity = ArtificialViscosity::new(coefficients, pairs, kernel, H, &materials);
        (points, viscosity)
    }

    /// A deterministic number in [0, 1).
    fn random(k: usize) -> f64 {
        let mut z = (k as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    }

    fn forces<const D: usize>(
        viscosity: &mut ArtificialViscosity<D>,
        x: &[Point<D>],
        v: &[Point<D>],
    ) -> Vec<Point<D>> {
        let masses = vec![1000.0 * H.powi(D as i32); x.len()];
        let deformation: Vec<Tensor<D>> = (0..x.len())
            .map(|i| Tensor::<D>::identity() * (1.0 + 0.01 * random(i)))
            .collect();
        viscosity.evaluate(x, v, &masses, &deformation);
        viscosity.force.clone()
    }

    fn random_velocities<const D: usize>(n: usize) -> Vec<Point<D>> {
        (0..n)
            .map(|i| Point::<D>::from_fn(|c, _| 2.0 * random(7919 * i + c) - 1.0))
            .collect()
    }

    fn check<const D: usize>() {
        let (x, mut viscosity) = cloud::<D>(6, 0.3);
        let v = random_velocities::<D>(x.len());
        let f = forces(&mut viscosity, &x, &v);
        let scale: f64 = f.iter().map(|f| f.norm()).sum();
        assert!(scale > 0.0, "a random field must feel the viscosity");
        // Σ f = 0 (Π_ij = Π_ji, ∇_i W_ij = −∇_j W_ji).
        let total: Point<D> = f.iter().sum();
        assert!(total.norm() < 1e-13 * scale, "Σ f = {total}");
        // Dissipative: Σ f·v < 0.
        let power: f64 = f.iter().zip(&v).map(|(f, v)| f.dot(v)).sum();
        assert!(power < 0.0, "power {power}");
        // Rigid translation: v_ij = 0, no force at all.
        let translation = vec![Point::<D>::from_fn(|c, _| 1.0 + c as f64); x.len()];
        let f = forces(&mut viscosity, &x, &translation);
        assert!(f.iter().all(|f| *f == Point::<D>::zeros()));
        // The same thread count or another: the same bits.
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let three = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        let a = one.install(|| forces(&mut viscosity, &x, &v));
        let b = three.install(|| forces(&mut viscosity, &x, &v));
        assert_eq!(a, b);
    }

    #[test]
    fn the_viscosity_conserves_momentum_dissipates_and_ignores_translations_2d() {
        check::<2>();
    }

    #[test]
    fn the_viscosity_conserves_momentum_dissipates_and_ignores_translations_3d() {
        check::<3>();
    }

    /// A rigid rotation `v = ω × x` has `v_ij·x_ij = 0` for every pair: exactly so on a lattice
    /// of binary coordinates, so no pair approaches and no force acts; on a jittered cloud
    /// `v_ij·x_ij` is round-off and so is the force.
    #[test]
    fn a_rigid_rotation_feels_no_viscosity() {
        let rotation = |x: &[Point<2>]| -> Vec<Point<2>> {
            x.iter()
                .map(|p| Point::<2>::new(-3.0 * p[1], 3.0 * p[0]))
                .collect()
        };
        let (x, mut viscosity) = cloud::<2>(8, 0.0);
        let v = rotation(&x);
        for i in 0..x.len() {
            for &j in viscosity.pairs.neighbours(i) {
                let j = j as usize;
                assert_eq!((v[i] - v[j]).dot(&(x[i] - x[j])), 0.0);
            }
        }
        let f = forces(&mut viscosity, &x, &v);
        assert!(f.iter().all(|f| *f == Point::<2>::zeros()));
        let (x, mut viscosity) = cloud::<2>(8, 0.3);
        let rough: f64 = forces(&mut viscosity, &x, &random_velocities(x.len()))
            .iter()
            .map(|f| f.norm())
            .fold(0.0, f64::max);
        let v = rotation(&x);
        let largest = forces(&mut viscosity, &x, &v)
            .iter()
            .map(|f| f.norm())
            .fold(0.0, f64::max);
        assert!(largest < 1e-12 * rough, "{largest} against {rough}");
    }
}
