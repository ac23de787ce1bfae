//! The oscillating plate of Gray, Monaghan & Swift (2001).

use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal_core::discretise::{discretise, BoundaryChoice, Discretisation, DiscretisationSpec};
use nodal_core::geometry::Cuboid;
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::operator::GradientKind;
use nodal_core::Point;

use super::ReferenceError;

use crate::loads::TimeFunction;
use crate::material::{Material, MaterialModel};
use crate::modes::CANTILEVER_FIRST_MODE_KL;
use crate::probe::Quantity;
use crate::problem::{Action, Condition, InitialVelocity, NodeSet, ProbeSpec, Problem};

/// The oscillating plate of Gray, Monaghan & Swift (2001), as SPHinXsys and PySPH run it: a
/// plate of length `L` and thickness `H` clamped over an insert of length `L_c` (`x < 0`),
/// neo-Hookean, released in its first bending mode `v_y = V_f c₀ f(x)/f(L)`,
/// `c₀ = √(K/ρ)`; total Lagrangian on a lattice of spacing `h` restricted to the plate, a
/// linearly consistent gradient (RSPH1 by default) with the exact compatibility correction,
/// Wendland C2 with `H = 2.6 h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OscillatingPlate {
    /// `L`.
    pub length: f64,
    /// `H`.
    pub thickness: f64,
    /// `L_c`.
    pub clamp: f64,
    /// Young's modulus `E`.
    pub young: f64,
    /// Poisson's ratio `ν`.
    pub poisson: f64,
    /// Density `ρ`.
    pub density: f64,
    /// `V_f`.
    pub wave_fraction: f64,
    /// `h`.
    pub spacing: f64,
    /// The gradient, corrected to compatibility: [`GradientKind::Rsph1`], or
    /// [`GradientKind::Mls2`] for bending with few particles across.
    pub gradient: GradientKind,
}

impl Default for OscillatingPlate {
    /// `L = 0.2`, `H = 0.02`, `L_c = 0.06`, `E = 2 MPa`, `ν = 0.3975`, `ρ = 1000`,
    /// `V_f = 0.05`, `h = 0.002` (1300 particles, PySPH's resolution), RSPH1.
    fn default() -> Self {
        Self {
            length: 0.2,
            thickness: 0.02,
            clamp: 0.06,
            young: 2.0e6,
            poisson: 0.3975,
            density: 1000.0,
            wave_fraction: 0.05,
            spacing: 0.002,
            gradient: GradientKind::Rsph1,
        }
    }
}

impl OscillatingPlate {
    /// The material.
    pub fn material(&self) -> Material {
        Material::from_young_poisson(
            MaterialModel::NeoHookean,
            self.young,
            self.poisson,
            self.density,
        )
    }

    /// The first period of linear thin-plate theory, `T = 2π/ω`,
    /// `ω² = E H² k⁴ / (12 ρ (1 − ν²))`, `kL = 1.875` (valid for small `V_f`).
    pub fn thin_plate_period(&self) -> f64 {
        let k = CANTILEVER_FIRST_MODE_KL / self.length;
        let omega_squared = self.young * self.thickness.powi(2) * k.powi(4)
            / (12.0 * self.density * (1.0 - self.poisson * self.poisson));
        2.0 * std::f64::consts::PI / omega_squared.sqrt()
    }

    /// The cloud, its discretisation and the kernel.
    ///
    /// # Errors
    /// [`ReferenceError`] when the spacing is not usable.
    pub fn discretise(
        &self,
    ) -> Result<(PointCloud<2>, Discretisation<2>, Kernel<2>), ReferenceError> {
        let half = 0.5 * self.thickness;
        let domain = Cuboid::new(
            Point::<2>::new(-self.clamp, -half),
            Point::<2>::new(self.length, half),
        )?;
        let spec = CloudSpec::uniform(self.spacing, Layout::Lattice, BoundaryMode::Embedded);
        let cloud = generate(&domain, &spec)?;
        let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * self.spacing)?;
        let operators = DiscretisationSpec {
            boundary: BoundaryChoice::Nodes,
            gradient: self.gradient,
            ..DiscretisationSpec::default()
        };
        let disc = discretise(&cloud, Some(&spec), &kernel, &domain, &operators)?;
        Ok((cloud, disc, kernel))
    }

    /// The problem on `cloud` to `end_time`: the clamp `x < 0` held, the bending mode, a probe
    /// `tip` on the y displacement at `(L, 0)`.
    pub fn problem(&self, cloud: &PointCloud<2>, end_time: f64) -> Problem<2> {
        let material = self.material();
        let clamp: Vec<u8> = cloud.points.iter().map(|x| u8::from(x[0] <= 0.0)).collect();
        let mut problem = Problem::new(material, end_time);
        problem.initial_velocity = InitialVelocity::cantilever_wave_fraction(
            0.0,
            self.length,
            self.wave_fraction,
            &material,
        );
        problem.conditions.push(Condition {
            nodes: NodeSet::flagged("clamp", &clamp),
            action: Action::Velocity([
                Some(TimeFunction::Constant(0.0)),
                Some(TimeFunction::Constant(0.0)),
            ]),
        });
        problem.probes.push(ProbeSpec {
            name: "tip".into(),
            position: Point::<2>::new(self.length, 0.0),
            quantity: Quantity::Displacement,
            component: 1,
        });
        problem
    }
}
