//! The stretched bar of the tension-instability literature (Swegle, Hicks & Attaway 1995; the
//! thesis slides after Vidal 2004), with its analytic force.

use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal_core::discretise::{
    discretise, BoundaryChoice, CorrectionChoice, Discretisation, DiscretisationSpec,
};
use nodal_core::geometry::Cuboid;
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::operator::GradientKind;
use nodal_core::Point;

use super::ReferenceError;
use crate::loads::TimeFunction;
use crate::material::{Material, Tensor};
use crate::problem::{Action, Condition, FormulationChoice, NodeSet, Problem};

/// A bar `[0, L] × [0, W]^{d−1}` held at `x < g` (`v_x = 0`, the other components free) and
/// pulled at `x > L − g` (`v_x = v`, the others free), so that it stretches uniaxially with free
/// lateral faces; a lattice of spacing `h` with embedded boundaries, Wendland C2 with
/// `H = 2.6 h`, RSPH1 on Voronoi volumes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StretchedBar {
    /// `L`.
    pub length: f64,
    /// `W` (the thickness in 2D, the side of the square section in 3D).
    pub width: f64,
    /// `g`, the length of each grip.
    pub grip: f64,
    /// `v`.
    pub pull_speed: f64,
    /// The material.
    pub material: Material,
    /// `h`.
    pub spacing: f64,
}

impl StretchedBar {
    /// The cloud, its discretisation and the kernel in dimension `D`, for `formulation`: the
    /// total Lagrangian runs on exactly corrected reference operators, the updated Lagrangian on
    /// uncorrected ones (it rebuilds its gradient on the current positions and takes only
    /// volumes and boundary terms from them).
    ///
    /// # Errors
    /// [`ReferenceError`] when the spacing is not usable.
    pub fn discretise<const D: usize>(
        &self,
        formulation: &FormulationChoice,
    ) -> Result<(PointCloud<D>, Discretisation<D>, Kernel<D>), ReferenceError>
    where
        nodal_core::volume::Dim<D>: nodal_core::volume::VoronoiCellsIn<D>,
    {
        let mut max = Point::<D>::repeat(self.width);
        max[0] = self.length;
        let domain = Cuboid::new(Point::<D>::zeros(), max)?;
        let spec = CloudSpec::uniform(self.spacing, Layout::Lattice, BoundaryMode::Embedded);
        let cloud = generate(&domain, &spec)?;
        let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 2.6 * self.spacing)?;
        let operators = DiscretisationSpec {
            gradient: GradientKind::Rsph1,
            correction: match formulation {
                FormulationChoice::TotalLagrangian | FormulationChoice::UpdatedReference { .. } => {
                    CorrectionChoice::Exact
                }
                FormulationChoice::UpdatedLagrangian { .. } => CorrectionChoice::None,
            },
            boundary: BoundaryChoice::Nodes,
            ..DiscretisationSpec::default()
        };
        let disc = discretise(&cloud, Some(&spec), &kernel, &domain, &operators)?;
        Ok((cloud, disc, kernel))
    }

    /// The problem on `cloud` to `end_time` in `formulation` with `c_hg = hourglass`: the grips
    /// `held` and `pulled`, whose reactions the run reports.
    pub fn problem<const D: usize>(
        &self,
        cloud: &PointCloud<D>,
        formulation: FormulationChoice,
        hourglass: f64,
        end_time: f64,
    ) -> Problem<D> {
        let mut problem = Problem::new(self.material, end_time);
        problem.formulation = formulation;
        problem.hourglass = hourglass;
        let grips = [
            ("held", 0.0, self.held_flags(cloud)),
            ("pulled", self.pull_speed, self.pulled_flags(cloud)),
        ];
        for (name, speed, flags) in grips {
            let mut velocity: [Option<TimeFunction>; D] = std::array::from_fn(|_| None);
            velocity[0] = Some(TimeFunction::Constant(speed));
            problem.conditions.push(Condition {
                nodes: NodeSet::flagged(name, &flags),
                action: Action::Velocity(velocity),
            });
        }
        problem
    }

    /// 1 for the particles of the held grip, `x < g`.
    pub fn held_flags<const D: usize>(&self, cloud: &PointCloud<D>) -> Vec<u8> {
        cloud
            .points
            .iter()
            .map(|x| u8::from(x[0] < self.grip))
            .collect()
    }

    /// 1 for the particles of the pulled grip, `x > L − g`.
    pub fn pulled_flags<const D: usize>(&self, cloud: &PointCloud<D>) -> Vec<u8> {
        let start = self.length - self.grip;
        cloud
            .points
            .iter()
            .map(|x| u8::from(x[0] > start))
            .collect()
    }

    /// The free length `ℓ₀` between the innermost held and pulled particles, which the pull
    /// lengthens: the stretch at time `t` is `λ = 1 + v t / ℓ₀`.
    pub fn free_length<const D: usize>(&self, cloud: &PointCloud<D>) -> f64 {
        let (held, pulled) = (self.held_flags(cloud), self.pulled_flags(cloud));
        let last_held = cloud
            .points
            .iter()
            .zip(&held)
            .filter(|(_, &f)| f == 1)
            .map(|(x, _)| x[0])
            .fold(f64::NEG_INFINITY, f64::max);
        let first_pulled = cloud
            .points
            .iter()
            .zip(&pulled)
            .filter(|(_, &f)| f == 1)
            .map(|(x, _)| x[0])
            .fold(f64::INFINITY, f64::min);
        first_pulled - last_held
    }

    /// The axial force of the bar stretched by `λ` with free lateral faces (per unit
    /// out-of-plane length in 2D, plane strain): `P₁₁ W^{d−1}` of the homogeneous state of
    /// [`uniaxial_stress_state`].
    pub fn analytic_force<const D: usize>(&self, stretch: f64) -> f64 {
        let (_, stress) = uniaxial_stress_state::<D>(&self.material, stretch);
        stress[(0, 0)] * self.width.powi(D as i32 - 1)
    }
}

/// The homogeneous uniaxial state of `material` stretched by `λ` along `x` with free lateral
/// faces: `F = diag(λ, λ_t, …)` with the lateral stretch `λ_t` solving `P₂₂(F) = 0` (bisection
/// on `(0, 1]` for `λ > 1`, on `[1, λ_max)` below; plane strain in 2D), and `P(F)`.
///
/// # Panics
/// If `λ` is not positive and finite.
pub fn uniaxial_stress_state<const D: usize>(
    material: &Material,
    stretch: f64,
) -> (Tensor<D>, Tensor<D>) {
    assert!(stretch.is_finite() && stretch > 0.0, "stretch {stretch}");
    let state = |lateral: f64| {
        let mut f = Tensor::<D>::identity() * lateral;
        f[(0, 0)] = stretch;
        let (_, p) = material.energy_and_stress(&f);
        (f, p)
    };
    let lateral_stress = |lateral: f64| state(lateral).1[(1, 1)];
    // P₂₂ grows with λ_t; bracket its root.
    let (mut low, mut high) = (1e-3, 1.0);
    while lateral_stress(high) < 0.0 && high < 1e3 {
        (low, high) = (high, 2.0 * high);
    }
    for _ in 0..200 {
        let mid = 0.5 * (low + high);
        if lateral_stress(mid) < 0.0 {
            low = mid;
        } else {
            high = mid;
        }
    }
    state(0.5 * (low + high))
}
