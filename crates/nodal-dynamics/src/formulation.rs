//! [`Formulation`]: how a body turns its motion into internal forces, and the total-Lagrangian
//! one, [`TotalLagrangian`].

use nodal_core::Point;

use crate::body::Body;
use crate::forces::Forces;
use crate::material::Tensor;
use crate::materials::Materials;
use crate::plastic_history::PlasticHistory;
use crate::plasticity::PlasticState;
use crate::stability::hourglass_frequency;

/// The internal forces of a body as a function of its motion; [`Simulation`](crate::Simulation)
/// integrates in time whatever formulation it is given.
pub trait Formulation<const D: usize>: Send + Sync + std::fmt::Debug {
    /// Reference positions `X_i`.
    fn reference(&self) -> &[Point<D>];
    /// Masses `m_i`.
    fn masses(&self) -> &[f64];
    /// Reference volumes `V⁰_i`.
    fn reference_volumes(&self) -> &[f64];
    /// The material of every particle.
    fn materials(&self) -> &Materials;
    /// Evaluates the forces at positions `x`, reached by a drift of `dt` with velocities `v`
    /// (history variables such as an integrated `F` advance with them; `dt = 0` evaluates the
    /// current state without advancing anything).
    fn evaluate(&mut self, x: &[Point<D>], v: &[Point<D>], dt: f64);
    /// `f_i` of the last evaluation.
    fn forces(&self) -> &[Point<D>];
    /// Stored energy per particle of the last evaluation.
    fn energies(&self) -> &[f64];
    /// `F_i` of the last evaluation.
    fn deformation(&self) -> &[Tensor<D>];
    /// The smallest distance between two particles that interact, at positions `x`.
    fn min_pair_distance(&self, x: &[Point<D>]) -> f64;
    /// The part of [`forces`](Self::forces) that does not derive from the stored energy (a
    /// stabilisation), whose work the energy balance counts with the external work; `None`
    /// when every force derives from it.
    fn nonconservative_forces(&self) -> Option<&[Point<D>]> {
        None
    }
    /// `(∇*1)_i` of the operator the last evaluation used, when it is not the reference one (an
    /// updated-Lagrangian gradient of the current positions); `None` otherwise.
    fn current_dual_one(&self) -> Option<Vec<Point<D>>> {
        None
    }
    /// `max_i |J_i / J^geo_i − 1|` at positions `x`: how far the volume change of the
    /// formulation's `F_i` is from that of the cloud, `F^geo_i = Σ_j (x_j − x_i) ⊗ a⁰_ij` on the
    /// reference stencils; `None` when `F_i` is that measure itself (total Lagrangian).
    fn geometry_mismatch(&self, _x: &[Point<D>]) -> Option<f64> {
        None
    }
    /// A bound on the highest frequency `ω_hg` of the hourglass control
    /// ([`stability::hourglass_frequency`](crate::stability::hourglass_frequency)), which the
    /// CFL condition adds to the elastic waves; 0 without the control.
    fn hourglass_frequency(&self) -> f64 {
        0.0
    }
    /// The plastic state of every particle at the positions of the last evaluation (`None` for
    /// an elastic body).
    fn plastic_states(&self) -> Option<&[PlasticState]> {
        None
    }
    /// How many times the reference configuration has moved to the current one (`None` when
    /// the formulation has no such updates).
    fn reference_updates(&self) -> Option<usize> {
        None
    }
    /// History variables to save in a checkpoint (none by default).
    fn state_variables(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Restores [`state_variables`](Self::state_variables).
    fn set_state_variables(&mut self, _values: &[f64]) {}
}

/// Operators of the reference configuration, built once: `F_i = I + Σ_j (u_j − u_i) ⊗ a_ij` and
/// the forces of [`Forces`], with the hourglass moduli `G_i = c_hg μ_i`, and the plastic state of
/// a plastic body.
#[derive(Clone, Debug)]
pub struct TotalLagrangian<const D: usize> {
    /// The reference configuration.
    pub body: Body<D>,
    /// The material of every particle.
    pub materials: Materials,
    /// `c_ij = G_i w_ij + G_j w_ji` per pair ([`Body::hourglass_stiffness`]), `G_i = c_hg μ_i`.
    hourglass_stiffness: Vec<f64>,
    /// `ω_hg` of [`Formulation::hourglass_frequency`].
    hourglass_frequency: f64,
    forces: Forces<D>,
    plastic: Option<PlasticHistory>,
}

impl<const D: usize> TotalLagrangian<D> {
    /// The formulation of `body`, its particles of `materials`, with hourglass coefficient
    /// `c_hg` (`G_i = c_hg μ_i`).
    ///
    /// # Panics
    /// If `materials` does not have one entry per particle.
    pub fn new(body: Body<D>, materials: Materials, hourglass: f64) -> Self {
        assert_eq!(materials.len(), body.len(), "one material per particle");
        let forces = Forces::new(&body);
        let hourglass_stiffness = body.hourglass_stiffness(&materials.hourglass_moduli(hourglass));
        let hourglass_frequency = if hourglass == 0.0 {
            0.0
        } else {
            // The pair misfit's stiffness is at most the one-sided one with the weights c_ij / 2.
            hourglass_frequency(
                &body.reference,
                &body.masses,
                body.neighbours.offsets(),
                body.neighbours.indices(),
                &body.gradient,
                &hourglass_stiffness,
                0.5,
            )
        };
        Self {
            body,
            hourglass_stiffness,
            hourglass_frequency,
            forces,
            plastic: PlasticHistory::new(&materials),
            materials,
        }
    }
}

impl<const D: usize> Formulation<D> for TotalLagrangian<D> {
    fn reference(&self) -> &[Point<D>] {
        &self.body.reference
    }

    fn masses(&self) -> &[f64] {
        &self.body.masses
    }

    fn reference_volumes(&self) -> &[f64] {
        &self.body.volumes
    }

    fn materials(&self) -> &Materials {
        &self.materials
    }

    fn evaluate(&mut self, x: &[Point<D>], _v: &[Point<D>], dt: f64) {
        if dt > 0.0 {
            if let Some(plastic) = &mut self.plastic {
                plastic.commit();
            }
        }
        self.forces.evaluate(
            &self.body,
            &self.materials,
            &self.hourglass_stiffness,
            self.plastic.as_mut(),
            x,
        );
    }

    fn forces(&self) -> &[Point<D>] {
        &self.forces.force
    }

    fn energies(&self) -> &[f64] {
        &self.forces.energy
    }

    fn deformation(&self) -> &[Tensor<D>] {
        &self.forces.deformation
    }

    fn hourglass_frequency(&self) -> f64 {
        self.hourglass_frequency
    }

    fn min_pair_distance(&self, x: &[Point<D>]) -> f64 {
        self.body.min_pair_distance_at(x)
    }

    fn plastic_states(&self) -> Option<&[PlasticState]> {
        self.plastic.as_ref().map(PlasticHistory::current)
    }

    /// The committed plastic states ([`PlasticHistory::values`]); nothing for an elastic body.
    fn state_variables(&self) -> Vec<f64> {
        self.plastic
            .as_ref()
            .map_or_else(Vec::new, PlasticHistory::values)
    }

    fn set_state_variables(&mut self, values: &[f64]) {
        if let Some(plastic) = &mut self.plastic {
            plastic.set_values(values);
        }
    }
}
