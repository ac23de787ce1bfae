//! [`Report`]: the figures of a run — energies, drift, probes, reactions, the motion of each
//! body — computed from its current state and history.

use nodal_core::neighbours::CellList;
use nodal_core::Point;

use super::Run;
use crate::probe::Quantity;
use crate::simulation::Energies;

/// The figures of one probe.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeFigures {
    /// Its name.
    pub name: String,
    /// The period of its signal ([`ZeroCrossings::period`](crate::ZeroCrossings::period)).
    pub period: Option<f64>,
    /// The largest value of its signal.
    pub max: f64,
    /// The smallest value.
    pub min: f64,
    /// Its last value (`None` before the first record).
    pub last: Option<f64>,
    /// For a displacement probe, the last coordinate of its particle along the component,
    /// `X_c + u_c` (say the final length of a bar from a probe at its end).
    pub last_coordinate: Option<f64>,
    /// The reference position of its particle.
    pub position: Vec<f64>,
}

/// The motion and energies of one body (a connected part of the cloud, or a part of the
/// problem), sums over its particles.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyMotion<const D: usize> {
    /// `M = Σ m_i`.
    pub mass: f64,
    /// `Σ m_i v_i / M`.
    pub velocity: Point<D>,
    /// `Σ m_i x_i / M`.
    pub centre: Point<D>,
    /// `Σ ½ m_i |v_i|²`.
    pub kinetic: f64,
    /// `Σ e_i`, the stored energy of its particles (strain and hourglass).
    pub stored: f64,
}

/// The largest `|J_i / J^geo_i − 1|` ([`Report::geometry_mismatch_max`]) of a run whose
/// stresses can be trusted: beyond it the integrated `F` has left the deformation of the cloud.
/// Set from the tension-bar scans (docs/validation.md): runs that held read 0.011–0.024, runs
/// that lost 19–40 % of the force 0.08–0.45. Below it a run is not proven right: a bar at
/// ν = 0.45 that loses 16 % reads 0.049 (its energy drift shows the failure).
pub const GEOMETRY_MISMATCH_LIMIT: f64 = 0.05;

/// The figures of a run at its current state.
#[derive(Clone, Debug, PartialEq)]
pub struct Report<const D: usize> {
    /// The energy accounts now.
    pub energies: Energies,
    /// `E(0)`.
    pub initial_energy: f64,
    /// [`History::drift_relative`](super::History::drift_relative).
    pub drift_relative: f64,
    /// Steps taken.
    pub steps: u64,
    /// Time reached.
    pub time: f64,
    /// The wave speed of the CFL condition.
    pub wave_speed: f64,
    /// The smallest distance between interacting particles over the finest spacing `h`.
    pub min_spacing_ratio: f64,
    /// The largest `max_i |J_i / J^geo_i − 1|` over the table rows
    /// ([`Formulation::geometry_mismatch`](crate::Formulation::geometry_mismatch)); `None` in
    /// the total-Lagrangian formulation.
    pub geometry_mismatch_max: Option<f64>,
    /// [`Formulation::reference_updates`](crate::Formulation::reference_updates).
    pub reference_updates: Option<usize>,
    /// The probes.
    pub probes: Vec<ProbeFigures>,
    /// The total reaction of each reaction set, by name.
    pub reactions: Vec<(String, Point<D>)>,
    /// The force of each wall on the particles now (empty without walls).
    pub wall_forces: Vec<Point<D>>,
    /// The largest overlap of a particle with a wall over the run, over `h`: how far a body's
    /// surface (half a contact distance outside its particles) went past a wall.
    pub wall_penetration_max: f64,
    /// `max_i ε̄ᵖ_i` now, which is the largest over the run (`ε̄ᵖ` never decreases); `None`
    /// for an elastic body.
    pub plastic_strain_max: Option<f64>,
}

impl<const D: usize> Report<D> {
    /// The warning of a run whose integrated `F` has left the cloud's deformation
    /// ([`GEOMETRY_MISMATCH_LIMIT`]), `None` when it follows it.
    pub fn geometry_warning(&self) -> Option<String> {
        let m = self.geometry_mismatch_max?;
        (m > GEOMETRY_MISMATCH_LIMIT).then(|| {
            format!(
                "the integrated F has left the deformation of the cloud: max |J/J_geo − 1| = {m:.3} \
                 (above {GEOMETRY_MISMATCH_LIMIT}); its stresses and reactions are not to be trusted \
                 — the stabilisation does not hold this run"
            )
        })
    }
}

impl<const D: usize> Run<D> {
    /// The run's figures now.
    pub fn report(&self) -> Report<D> {
        let simulation = &self.simulation;
        let reference = simulation.formulation.reference();
        Report {
            energies: simulation.energies,
            initial_energy: simulation.initial_energy,
            drift_relative: self.history.drift_relative(),
            steps: simulation.state.step,
            time: simulation.state.time,
            wave_speed: simulation.wave_speed(),
            min_spacing_ratio: simulation.min_pair_distance() / self.spacing,
            geometry_mismatch_max: self.history.geometry_mismatch,
            wall_forces: simulation
                .contact
                .as_ref()
                .map_or_else(Vec::new, |c| c.wall_forces(&simulation.state.positions)),
            wall_penetration_max: self.history.wall_overlap / self.spacing,
            plastic_strain_max: simulation
                .plastic_states()
                .map(|states| states.iter().map(|s| s.plastic_strain).fold(0.0, f64::max)),
            reference_updates: simulation.formulation.reference_updates(),
            probes: self
                .probes
                .iter()
                .map(|p| {
                    let last = p.crossings.last.map(|(_, s)| s);
                    ProbeFigures {
                        name: p.name.clone(),
                        period: p.crossings.period(),
                        max: p.max,
                        min: p.min,
                        last,
                        last_coordinate: last
                            .filter(|_| p.quantity == Quantity::Displacement)
                            .map(|u| reference[p.particle][p.component] + u),
                        position: reference[p.particle].iter().copied().collect(),
                    }
                })
                .collect(),
            reactions: self
                .reaction_sets
                .iter()
                .map(|(name, _)| name.clone())
                .zip(self.reaction_totals())
                .collect(),
        }
    }

    /// The mass, mass-weighted velocity and centre, and the kinetic and stored energies of each
    /// of `count` bodies, `body_of[i]` the body of particle `i` (summed in particle order).
    ///
    /// # Panics
    /// If `body_of` does not have one entry per particle below `count`.
    pub fn body_motion(&self, body_of: &[u32], count: usize) -> Vec<BodyMotion<D>> {
        let simulation = &self.simulation;
        let masses = simulation.formulation.masses();
        let state = &simulation.state;
        let mut mass = vec![0.0; count];
        let mut momentum = vec![Point::<D>::zeros(); count];
        let mut moment = vec![Point::<D>::zeros(); count];
        let mut kinetic = vec![0.0; count];
        let mut stored = vec![0.0; count];
        let energies = simulation.formulation.energies();
        for i in 0..simulation.len() {
            let b = body_of[i] as usize;
            mass[b] += masses[i];
            momentum[b] += state.velocities[i] * masses[i];
            moment[b] += state.positions[i] * masses[i];
            kinetic[b] += 0.5 * masses[i] * state.velocities[i].norm_squared();
            stored[b] += energies[i];
        }
        (0..count)
            .map(|b| BodyMotion {
                mass: mass[b],
                velocity: momentum[b] / mass[b],
                centre: moment[b] / mass[b],
                kinetic: kinetic[b],
                stored: stored[b],
            })
            .collect()
    }

    /// The smallest distance between particles of different bodies over `h`, capped at
    /// `cap` (found with a cell list of radius `cap h`).
    pub fn body_gap_ratio(&self, body_of: &[u32], cap: f64) -> f64 {
        let h = self.spacing;
        let positions = &self.simulation.state.positions;
        let radius = cap * h;
        let mut gap = radius;
        if let Ok(list) = CellList::new(positions, radius) {
            for (i, x) in positions.iter().enumerate() {
                list.for_each_within(x, |j| {
                    if body_of[j as usize] != body_of[i] {
                        gap = gap.min((positions[j as usize] - x).norm());
                    }
                });
            }
        }
        gap / h
    }
}
