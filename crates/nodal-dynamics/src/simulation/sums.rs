//! The sums over the particles that a step needs (energies, power, the largest speed and wall
//! overlap) and the checks that stop a run which goes wrong, in fixed chunks so that they do not
//! depend on the thread count.

use rayon::prelude::*;

use nodal_core::Point;

use super::Simulation;
use crate::error::{coordinates, DynamicsError};
use crate::tensor::determinant;

impl<const D: usize> Simulation<D> {
    /// The sums and checks of the current state, over fixed chunks of nodes in parallel and
    /// then over the chunks in order: the same bits for every thread count.
    pub(super) fn node_sums(&self) -> NodeSums {
        let state = &self.state;
        let bounds = self.settings.bounds.as_ref();
        let (masses, energies) = (self.formulation.masses(), self.formulation.energies());
        let nonconservative = self.formulation.nonconservative_forces();
        let plastic = self.formulation.plastic_states();
        let volumes = self.formulation.reference_volumes();
        let viscosity = self.viscosity.as_ref();
        let contact = self.contact.as_ref();
        let chunk = |range: std::ops::Range<usize>| {
            let mut sums = NodeSums::default();
            for i in range {
                let (x, v) = (&state.positions[i], &state.velocities[i]);
                let speed_squared = v.norm_squared();
                sums.kinetic += 0.5 * masses[i] * speed_squared;
                for c in 0..D {
                    if self.prescribed.is_prescribed(i, c) {
                        sums.prescribed_kinetic += 0.5 * masses[i] * v[c] * v[c];
                    }
                }
                sums.stored += energies[i];
                if let Some(plastic) = plastic {
                    sums.plastic_work += volumes[i] * plastic[i].plastic_work;
                }
                if let Some(contact) = contact {
                    sums.stored += contact.energy[i];
                    sums.wall_overlap = sums.wall_overlap.max(contact.wall_overlap[i]);
                    if contact.has_friction() {
                        // On prescribed components the constraint takes the friction.
                        let f = contact.friction_on(i);
                        for c in 0..D {
                            if !self.prescribed.is_prescribed(i, c) {
                                sums.friction_power += f[c] * v[c];
                            }
                        }
                    }
                }
                sums.power += (self.external[i] + self.reaction(i)).dot(v);
                if let Some(f) = nonconservative {
                    sums.power += f[i].dot(v);
                }
                if let Some(viscosity) = viscosity {
                    sums.power += viscosity.force[i].dot(v);
                }
                sums.speed = sums.speed.max(speed_squared);
                let first = |slot: &mut Option<usize>, bad: bool| {
                    if bad && slot.is_none() {
                        *slot = Some(i);
                    }
                };
                first(&mut sums.bad_position, !is_finite(x));
                first(&mut sums.bad_energy, !energies[i].is_finite());
                first(&mut sums.bad_velocity, !is_finite(v));
                if let Some((low, high)) = bounds {
                    first(
                        &mut sums.outside,
                        (0..D).any(|c| x[c] < low[c] || x[c] > high[c]),
                    );
                }
            }
            sums
        };
        let n = self.len();
        let chunks: Vec<NodeSums> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|k| chunk(k * CHUNK..((k + 1) * CHUNK).min(n)))
            .collect();
        let mut total = chunks
            .into_iter()
            .fold(NodeSums::default(), NodeSums::combine);
        total.speed = total.speed.sqrt();
        total
    }

    pub(super) fn check(&self) -> Result<(), DynamicsError> {
        let (state, previous, sums) = (&self.state, &self.previous, &self.sums);
        let (step, time) = (state.step, state.time);
        if let Some(i) = sums.bad_position {
            return Err(DynamicsError::NonFinite {
                particle: i,
                what: "position",
                position: coordinates(&previous[i]),
                step,
                time,
            });
        }
        if let Some(i) = sums.bad_energy {
            return Err(DynamicsError::Inverted {
                particle: i,
                determinant: determinant(&self.deformation()[i]),
                position: coordinates(&state.positions[i]),
                step,
                time,
            });
        }
        if let Some(i) = sums.bad_velocity {
            return Err(DynamicsError::NonFinite {
                particle: i,
                what: "velocity",
                position: coordinates(&previous[i]),
                step,
                time,
            });
        }
        if let Some(i) = sums.outside {
            return Err(DynamicsError::Escaped {
                particle: i,
                position: coordinates(&state.positions[i]),
                step,
                time,
            });
        }
        let scale = self.initial_energy.abs()
            + self.energies.external_work.abs()
            + 1e-6 * self.formulation.materials().softest_shear() * self.volume;
        let limit = self.settings.energy_limit * scale;
        let energy = self.energies.kinetic + self.energies.stored;
        if energy > limit {
            let (particle, _) = state
                .velocities
                .iter()
                .enumerate()
                .map(|(i, v)| (i, v.norm()))
                .fold((0, -1.0), |best, c| if c.1 > best.1 { c } else { best });
            return Err(DynamicsError::EnergyBlowUp {
                energy,
                limit,
                particle,
                position: coordinates(&state.positions[particle]),
                step,
                time,
            });
        }
        Ok(())
    }
}

/// Nodes per chunk of the parallel sums (fixed, so that sums do not depend on the thread count).
const CHUNK: usize = 4096;

/// Sums over the nodes, and the first node failing each check.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct NodeSums {
    pub(super) kinetic: f64,
    /// `½ Σ m_i v_ic²` over the prescribed components.
    pub(super) prescribed_kinetic: f64,
    pub(super) stored: f64,
    /// `W_p = Σ_i V⁰_i w_p,i`.
    pub(super) plastic_work: f64,
    pub(super) power: f64,
    /// `Σ_i f_t,i·v_i` of the walls' friction, over the components that are not prescribed.
    pub(super) friction_power: f64,
    /// `max_i |v_i|` (squared until the final combination).
    pub(super) speed: f64,
    /// The largest overlap of a particle with a wall.
    pub(super) wall_overlap: f64,
    pub(super) bad_position: Option<usize>,
    pub(super) bad_energy: Option<usize>,
    pub(super) bad_velocity: Option<usize>,
    pub(super) outside: Option<usize>,
}

impl NodeSums {
    /// `self` then `later` (a chunk of higher indices).
    fn combine(self, later: Self) -> Self {
        Self {
            kinetic: self.kinetic + later.kinetic,
            prescribed_kinetic: self.prescribed_kinetic + later.prescribed_kinetic,
            stored: self.stored + later.stored,
            plastic_work: self.plastic_work + later.plastic_work,
            power: self.power + later.power,
            friction_power: self.friction_power + later.friction_power,
            speed: self.speed.max(later.speed),
            wall_overlap: self.wall_overlap.max(later.wall_overlap),
            bad_position: self.bad_position.or(later.bad_position),
            bad_energy: self.bad_energy.or(later.bad_energy),
            bad_velocity: self.bad_velocity.or(later.bad_velocity),
            outside: self.outside.or(later.outside),
        }
    }
}

fn is_finite<const D: usize>(p: &Point<D>) -> bool {
    p.iter().all(|c| c.is_finite())
}
