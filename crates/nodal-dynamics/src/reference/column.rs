//! The twisting column of Lee et al. (2016), the 3D large-deformation test of SPHinXsys
//! (`test_3d_twisting_column`).

use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal_core::discretise::{
    discretise, BoundaryChoice, CorrectionChoice, Discretisation, DiscretisationSpec,
};
use nodal_core::expression::Expression;
use nodal_core::geometry::Cuboid;
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::Point;

use super::ReferenceError;
use crate::loads::TimeFunction;
use crate::material::{Material, MaterialModel};
use crate::problem::{Action, Condition, InitialVelocity, NodeSet, Problem};

/// A neo-Hookean column `[−W/2, W/2]² × [−g, L]` clamped below `z = 0`, released with the
/// angular velocity `ω(z) = ω₀ sin(π z / 2L)` about its axis: `v = ω(z) (−y, x, 0)`. A lattice
/// of spacing `h` with embedded boundaries, Wendland C2 with `H = 2.6 h`, RSPH1 on Voronoi
/// volumes, the compatibility correction `correction`, total Lagrangian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwistingColumn {
    /// `W`, the side of the square section.
    pub width: f64,
    /// `L`, the free height.
    pub height: f64,
    /// `g`, the depth of the clamped base below `z = 0`.
    pub base: f64,
    /// `ω₀`.
    pub angular_velocity: f64,
    /// The material.
    pub material: Material,
    /// `h`.
    pub spacing: f64,
    /// The compatibility correction of the reference gradient.
    pub correction: CorrectionChoice,
}

impl Default for TwistingColumn {
    /// `W = 1`, `L = 6`, `g = 0.3`, `ω₀ = 100 rad/s`, `E = 17 MPa`, `ν = 0.45`, `ρ = 1100`,
    /// `h = 0.1` (6 300 particles), the exact correction: `cases/twisting_column_3d.toml`.
    fn default() -> Self {
        Self {
            width: 1.0,
            height: 6.0,
            base: 0.3,
            angular_velocity: 100.0,
            material: Material::from_young_poisson(MaterialModel::NeoHookean, 1.7e7, 0.45, 1100.0),
            spacing: 0.1,
            correction: CorrectionChoice::Exact,
        }
    }
}

impl TwistingColumn {
    /// The cloud, its discretisation and the kernel.
    ///
    /// # Errors
    /// [`ReferenceError`] when the spacing is not usable.
    pub fn discretise(
        &self,
    ) -> Result<(PointCloud<3>, Discretisation<3>, Kernel<3>), ReferenceError> {
        let half = 0.5 * self.width;
        let domain = Cuboid::new(
            Point::<3>::new(-half, -half, -self.base),
            Point::<3>::new(half, half, self.height),
        )?;
        let spec = CloudSpec::uniform(self.spacing, Layout::Lattice, BoundaryMode::Embedded);
        let cloud = generate(&domain, &spec)?;
        let kernel = Kernel::<3>::new(KernelKind::WendlandC2, 2.6 * self.spacing)?;
        let operators = DiscretisationSpec {
            boundary: BoundaryChoice::Nodes,
            correction: self.correction,
            ..DiscretisationSpec::default()
        };
        let disc = discretise(&cloud, Some(&spec), &kernel, &domain, &operators)?;
        Ok((cloud, disc, kernel))
    }

    /// The problem on `cloud` to `end_time`: the base `z < 0` held, the twist, hourglass
    /// control `c_hg = 0.05`.
    pub fn problem(&self, cloud: &PointCloud<3>, end_time: f64) -> Problem<3> {
        let base: Vec<u8> = cloud.points.iter().map(|x| u8::from(x[2] <= 0.0)).collect();
        let mut problem = Problem::new(self.material, end_time);
        let omega = format!(
            "{} * sin(pi * z / {})",
            self.angular_velocity,
            2.0 * self.height
        );
        let field = [
            format!("-({omega}) * y"),
            format!("({omega}) * x"),
            "0".into(),
        ];
        problem.initial_velocity = InitialVelocity::Field(
            field
                .iter()
                .map(|e| Expression::parse(e).expect("a valid expression"))
                .collect(),
        );
        problem.hourglass = 0.05;
        let held = Some(TimeFunction::Constant(0.0));
        problem.conditions.push(Condition {
            nodes: NodeSet::flagged("base", &base),
            action: Action::Velocity([held.clone(), held.clone(), held]),
        });
        problem
    }
}
