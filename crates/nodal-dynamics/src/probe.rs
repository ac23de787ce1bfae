//! [`Probe`]: one particle followed through a run, with the extremes and zero crossings of a
//! chosen component, kept online (constant memory however long the run).

use nodal_core::Point;

use crate::simulation::Simulation;
use crate::stress::{embedded_cauchy_stress, von_mises};
use crate::tensor::determinant;
use crate::Tensor;

/// What a probe's scalar signal reads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Quantity {
    /// `u = x − X`, a component by axis.
    #[default]
    Displacement,
    /// `v`, a component by axis.
    Velocity,
    /// The Cauchy stress `σ`, a component in the order of [`stress_components`].
    Stress,
    /// The von Mises stress `√(3/2 s:s)` (one component).
    VonMises,
    /// `J = det F` (one component).
    Jacobian,
}

impl Quantity {
    /// How many components the quantity has in `D` dimensions.
    pub fn components(self, dimension: usize) -> usize {
        match self {
            Quantity::Displacement | Quantity::Velocity => dimension,
            Quantity::Stress => stress_components(dimension).len(),
            Quantity::VonMises | Quantity::Jacobian => 1,
        }
    }
}

/// The stress components a probe records: 2D (plane strain) `xx, yy, zz, xy`; 3D
/// `xx, yy, zz, yz, xz, xy` (Voigt order), as index pairs of `σ`.
pub fn stress_components(dimension: usize) -> &'static [(usize, usize, &'static str)] {
    const TWO: [(usize, usize, &str); 4] = [(0, 0, "xx"), (1, 1, "yy"), (2, 2, "zz"), (0, 1, "xy")];
    const THREE: [(usize, usize, &str); 6] = [
        (0, 0, "xx"),
        (1, 1, "yy"),
        (2, 2, "zz"),
        (1, 2, "yz"),
        (0, 2, "xz"),
        (0, 1, "xy"),
    ];
    if dimension == 2 {
        &TWO
    } else {
        &THREE
    }
}

/// What a probe reads of its particle at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Reading<const D: usize> {
    /// `u = x − X`.
    pub displacement: Point<D>,
    /// `v`.
    pub velocity: Point<D>,
    /// The Cauchy stress `σ` (3D; in 2D with the plane-strain `σ_zz`).
    pub stress: Tensor<3>,
    /// The von Mises stress.
    pub von_mises: f64,
    /// `J = det F`.
    pub jacobian: f64,
}

impl<const D: usize> Reading<D> {
    /// Every value in the order of the probe table's columns: `u`, `v`, `σ` (in the order of
    /// [`stress_components`]), von Mises, `J`.
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        let stress = stress_components(D)
            .iter()
            .map(|&(a, b, _)| self.stress[(a, b)]);
        self.displacement
            .iter()
            .chain(self.velocity.iter())
            .copied()
            .chain(stress)
            .chain([self.von_mises, self.jacobian])
    }

    /// Component `k` of `quantity`.
    pub fn signal(&self, quantity: Quantity, k: usize) -> f64 {
        match quantity {
            Quantity::Displacement => self.displacement[k],
            Quantity::Velocity => self.velocity[k],
            Quantity::Stress => {
                let (a, b, _) = stress_components(D)[k];
                self.stress[(a, b)]
            }
            Quantity::VonMises => self.von_mises,
            Quantity::Jacobian => self.jacobian,
        }
    }
}

/// Zero crossings of a sampled signal, linearly interpolated, kept as they come.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ZeroCrossings {
    /// The last sample `(t, s)`.
    pub last: Option<(f64, f64)>,
    /// Times where `s` went from negative to non-negative.
    pub upward: Vec<f64>,
    /// Times where `s` went from positive to non-positive.
    pub downward: Vec<f64>,
}

impl ZeroCrossings {
    /// Adds the sample `s(t)` (times increasing).
    pub fn push(&mut self, t: f64, s: f64) {
        if let Some((t0, s0)) = self.last {
            let crossing = || t0 + (t - t0) * s0 / (s0 - s);
            if s0 < 0.0 && s >= 0.0 {
                self.upward.push(crossing());
            } else if s0 > 0.0 && s <= 0.0 {
                self.downward.push(crossing());
            }
        }
        self.last = Some((t, s));
    }

    /// The period: the mean spacing of successive upward crossings and that of successive
    /// downward ones, averaged when both exist. A constant offset of the signal biases the two
    /// in opposite directions and cancels in the average. `None` with fewer than two crossings
    /// of each direction.
    pub fn period(&self) -> Option<f64> {
        let mean_spacing =
            |c: &[f64]| (c.len() >= 2).then(|| (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64);
        match (mean_spacing(&self.upward), mean_spacing(&self.downward)) {
            (Some(u), Some(d)) => Some(0.5 * (u + d)),
            (u, d) => u.or(d),
        }
    }
}

/// The particle nearest to a named reference position, and the extremes and zero crossings of
/// one component of its displacement or velocity.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Probe {
    /// Its name.
    pub name: String,
    /// The particle (nearest in the reference configuration; the lowest index on ties).
    pub particle: usize,
    /// What the signal reads.
    pub quantity: Quantity,
    /// Which component.
    pub component: usize,
    /// The largest value seen.
    pub max: f64,
    /// The smallest value seen.
    pub min: f64,
    /// Its zero crossings.
    pub crossings: ZeroCrossings,
}

impl Probe {
    /// The probe on the reference particle nearest to `position`.
    ///
    /// # Panics
    /// If `reference` is empty or `component` is not one of `quantity`'s
    /// ([`Quantity::components`]).
    pub fn nearest<const D: usize>(
        name: &str,
        position: &Point<D>,
        reference: &[Point<D>],
        quantity: Quantity,
        component: usize,
    ) -> Self {
        assert!(
            component < quantity.components(D),
            "component {component} of {quantity:?} in {D}D"
        );
        // `|x − p|`, not its square, which overflows for a probe far away (all would tie at ∞).
        let particle = reference
            .iter()
            .enumerate()
            .map(|(i, x)| (i, (x - position).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a probe needs particles")
            .0;
        Self {
            name: name.to_string(),
            particle,
            quantity,
            component,
            max: f64::NEG_INFINITY,
            min: f64::INFINITY,
            crossings: ZeroCrossings::default(),
        }
    }

    /// What the particle reads now: its displacement, velocity, and the Cauchy stress, von
    /// Mises stress and Jacobian of its `F` (as the frames show them, [`crate::stress`]).
    pub fn read<const D: usize>(&self, simulation: &Simulation<D>) -> Reading<D> {
        let i = self.particle;
        let f = &simulation.deformation()[i];
        let state = simulation.plastic_states().map(|s| &s[i]);
        let sigma = embedded_cauchy_stress(simulation.formulation.materials().at(i), f, state);
        Reading {
            displacement: simulation.state.positions[i] - simulation.formulation.reference()[i],
            velocity: simulation.state.velocities[i],
            stress: sigma,
            von_mises: von_mises(&sigma),
            jacobian: determinant(f),
        }
    }

    /// The probe's signal now, its chosen component of its quantity; the stress is evaluated
    /// only for the quantities that need it.
    pub fn signal<const D: usize>(&self, simulation: &Simulation<D>) -> f64 {
        let (i, k) = (self.particle, self.component);
        match self.quantity {
            Quantity::Displacement => {
                simulation.state.positions[i][k] - simulation.formulation.reference()[i][k]
            }
            Quantity::Velocity => simulation.state.velocities[i][k],
            Quantity::Jacobian => determinant(&simulation.deformation()[i]),
            Quantity::Stress | Quantity::VonMises => self.read(simulation).signal(self.quantity, k),
        }
    }

    /// Records the signal of the current state (extremes, zero crossings).
    pub fn record<const D: usize>(&mut self, simulation: &Simulation<D>) {
        let s = self.signal(simulation);
        self.max = self.max.max(s);
        self.min = self.min.min(s);
        self.crossings.push(simulation.state.time, s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_of_an_offset_sine() {
        let mut crossings = ZeroCrossings::default();
        for k in 0..20_000 {
            let t = k as f64 * 1e-4;
            crossings.push(t, (2.0 * std::f64::consts::PI * t / 0.254).sin() + 0.1);
            if k == 99 {
                assert_eq!(crossings.period(), None);
            }
        }
        let p = crossings.period().unwrap();
        assert!((p - 0.254).abs() < 1e-6, "{p}");
    }

    #[test]
    fn nearest_particle() {
        let points = [Point::<2>::new(0.0, 0.0), Point::<2>::new(1.0, 0.0)];
        let probe = Probe::nearest(
            "p",
            &Point::<2>::new(0.7, 0.1),
            &points,
            Quantity::Velocity,
            1,
        );
        assert_eq!(probe.particle, 1);
        // Far away (where squared distances overflow): still the nearest, found by the fuzzer.
        let far = Point::<2>::new(-1e300, 0.1);
        let probe = Probe::nearest("p", &far, &points, Quantity::Velocity, 1);
        assert_eq!(probe.particle, 0);
    }
}
