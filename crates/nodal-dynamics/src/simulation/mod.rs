//! [`Simulation`]: velocity-Verlet time integration of a body (any [`Formulation`]) under [`Loads`], with the
//! energy balance and the checks that stop a run which goes wrong.

use rayon::prelude::*;

use nodal_core::Point;

use crate::contact::Contact;
use crate::error::DynamicsError;
use crate::formulation::Formulation;
use crate::loads::{external_forces, Loads, Prescribed};
use crate::viscosity::ArtificialViscosity;

mod sums;

use sums::NodeSums;

/// Numerical settings of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings<const D: usize> {
    /// Nominal particle spacing `h` (length), the length of the CFL condition.
    pub spacing: f64,
    /// CFL number: `Δt = cfl · h / (c + max_i |v_i|)`, with `c` of
    /// [`Simulation::wave_speed`]: the dilatational wave speed, the hourglass control's and the
    /// penalty springs'.
    pub cfl: f64,
    /// A fixed time step instead of the CFL condition.
    pub time_step: Option<f64>,
    /// Mass-proportional damping `ζ` (1/time): `m dv/dt = f − ζ m v`.
    pub damping: f64,
    /// The run stops when kinetic + stored energy exceeds this factor times
    /// `|E(0)| + |W_ext| + 10⁻⁶ μ V_tot`.
    pub energy_limit: f64,
    /// A box no particle may leave.
    pub bounds: Option<(Point<D>, Point<D>)>,
}

/// Positions, velocities and time.
#[derive(Clone, Debug, PartialEq)]
pub struct State<const D: usize> {
    /// `x_i`.
    pub positions: Vec<Point<D>>,
    /// `v_i`.
    pub velocities: Vec<Point<D>>,
    /// `t`.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
}

/// The energy balance `E = K + U + D + W_p − W = E(0)` (conserved up to the integration error).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energies {
    /// Kinetic energy `K = ½ Σ m_i |v_i|²`.
    pub kinetic: f64,
    /// Stored energy `U` (strain plus hourglass).
    pub stored: f64,
    /// Work `W` of the external forces, of the prescribed velocities (their reactions, and the
    /// kinetic energy they give the prescribed components when they change with time) and of
    /// the forces that do not derive from `U` (a stabilisation).
    pub external_work: f64,
    /// Energy `D` taken by the damping and by the walls' friction.
    pub dissipated: f64,
    /// The plastic work `W_p = Σ_i V⁰_i w_p,i` ([`crate::plasticity`]): the energy plastic
    /// flow took out of the stored one (dissipated as heat, or locked in the hardening).
    pub plastic_work: f64,
}

impl Energies {
    /// `K + U + D + W_p − W`.
    pub fn total(&self) -> f64 {
        self.kinetic + self.stored + self.dissipated + self.plastic_work - self.external_work
    }
}

/// What a checkpoint holds of a run: enough to continue it bit for bit.
#[derive(Clone, Debug, PartialEq)]
pub struct Saved<const D: usize> {
    /// Positions, velocities, time, steps.
    pub state: State<D>,
    /// The formulation's history ([`Formulation::state_variables`]).
    pub variables: Vec<f64>,
    /// The energy accounts; only `external_work` and `dissipated` are read.
    pub energies: Energies,
    /// `E(0)`.
    pub initial_energy: f64,
}

/// A body in motion.
#[derive(Debug)]
pub struct Simulation<const D: usize> {
    /// How the motion makes internal forces.
    pub formulation: Box<dyn Formulation<D>>,
    /// Contact between bodies, if any.
    pub contact: Option<Contact<D>>,
    /// Artificial viscosity, if any (set by [`with_viscosity`](Self::with_viscosity)).
    pub viscosity: Option<ArtificialViscosity<D>>,
    /// Numerical settings.
    pub settings: Settings<D>,
    /// The current state.
    pub state: State<D>,
    /// The current energies.
    pub energies: Energies,
    /// `E(0)`.
    pub initial_energy: f64,
    prescribed: Prescribed<D>,
    external: Vec<Point<D>>,
    acceleration: Vec<Point<D>>,
    previous: Vec<Point<D>>,
    sums: NodeSums,
    /// `V_tot = Σ V⁰_i`, the volume of the energy floor.
    volume: f64,
    /// `ω_c` of [`Contact::frequency`] (0 without contact).
    contact_frequency: f64,
}

impl<const D: usize> Simulation<D> {
    /// Starts at rest in the reference configuration with `velocities` (prescribed components
    /// are overwritten by their values at `t = 0`).
    ///
    /// # Panics
    /// If `velocities` does not have one entry per node.
    pub fn new(
        formulation: Box<dyn Formulation<D>>,
        contact: Option<Contact<D>>,
        loads: &Loads<D>,
        settings: Settings<D>,
        mut velocities: Vec<Point<D>>,
    ) -> Self {
        let n = formulation.reference().len();
        assert_eq!(velocities.len(), n, "initial velocities");
        let prescribed = Prescribed::new(loads, n);
        let external = external_forces(loads, formulation.masses());
        let values = prescribed.values_at(0.0);
        for (i, v) in velocities.iter_mut().enumerate() {
            prescribed.apply(i, v, &values);
        }
        let state = State {
            positions: formulation.reference().to_vec(),
            velocities,
            time: 0.0,
            step: 0,
        };
        let contact_frequency = contact
            .as_ref()
            .map_or(0.0, |c| c.frequency(formulation.masses()));
        let mut simulation = Self {
            formulation,
            contact,
            viscosity: None,
            settings,
            state,
            energies: Energies::default(),
            initial_energy: 0.0,
            prescribed,
            external,
            acceleration: vec![Point::<D>::zeros(); n],
            previous: vec![Point::<D>::zeros(); n],
            sums: NodeSums::default(),
            volume: 0.0,
            contact_frequency,
        };
        simulation.volume = simulation.formulation.reference_volumes().iter().sum();
        simulation.evaluate(0.0);
        simulation.sums = simulation.node_sums();
        simulation.energies.kinetic = simulation.sums.kinetic;
        simulation.energies.stored = simulation.sums.stored;
        simulation.energies.plastic_work = simulation.sums.plastic_work;
        simulation.initial_energy = simulation.energies.total();
        simulation
    }

    /// Continues from a [`Saved`] run: the forces, sums and accelerations are recomputed from
    /// it, so the run goes on bit for bit as if it had not stopped.
    ///
    /// # Panics
    /// If the saved state does not have one position and one velocity per node.
    pub fn resume(
        formulation: Box<dyn Formulation<D>>,
        contact: Option<Contact<D>>,
        loads: &Loads<D>,
        settings: Settings<D>,
        saved: Saved<D>,
    ) -> Self {
        let n = formulation.reference().len();
        assert_eq!(saved.state.positions.len(), n, "positions");
        let velocities = saved.state.velocities.clone();
        let mut simulation = Self::new(formulation, contact, loads, settings, velocities);
        simulation.state = saved.state;
        simulation.formulation.set_state_variables(&saved.variables);
        simulation.evaluate(0.0);
        simulation.sums = simulation.node_sums();
        simulation.energies = Energies {
            kinetic: simulation.sums.kinetic,
            stored: simulation.sums.stored,
            plastic_work: simulation.sums.plastic_work,
            ..saved.energies
        };
        simulation.initial_energy = saved.initial_energy;
        simulation
    }

    /// The same run with an artificial viscosity, whose force joins the internal ones and whose
    /// work (dissipation, `≤ 0`) the energy balance counts with the external work. The forces
    /// are evaluated again; the energies are unchanged (the viscosity stores none). After
    /// [`resume`](Self::resume) this first viscous force sees the full-step velocities, where an
    /// uninterrupted run had the half-step ones: give it back the saved
    /// [`viscous_forces`](Self::viscous_forces) with
    /// [`restore_viscous_forces`](Self::restore_viscous_forces) to continue bit for bit.
    pub fn with_viscosity(mut self, viscosity: ArtificialViscosity<D>) -> Self {
        self.viscosity = Some(viscosity);
        self.evaluate(0.0);
        self.sums = self.node_sums();
        self
    }

    /// The viscous forces of the last evaluation (what a checkpoint keeps), if there is a
    /// viscosity.
    pub fn viscous_forces(&self) -> Option<&[Point<D>]> {
        self.viscosity.as_ref().map(|v| v.force.as_slice())
    }

    /// Puts back the viscous forces of the step a checkpoint was written at, and the
    /// accelerations and sums that depend on them; nothing without a viscosity.
    ///
    /// # Panics
    /// If `forces` does not hold one force per particle.
    pub fn restore_viscous_forces(&mut self, forces: Vec<Point<D>>) {
        assert_eq!(forces.len(), self.len(), "one viscous force per particle");
        if let Some(viscosity) = &mut self.viscosity {
            viscosity.force = forces;
            self.accelerations();
            self.sums = self.node_sums();
        }
    }

    /// The walls' friction forces of the last evaluation (what a checkpoint keeps: one per
    /// particle and wall, [`Contact::friction`]), if a wall has friction.
    pub fn friction_forces(&self) -> Option<&[Point<D>]> {
        self.contact
            .as_ref()
            .filter(|c| c.has_friction())
            .map(|c| c.friction.as_slice())
    }

    /// Puts back the friction forces of the step a checkpoint was written at (computed with the
    /// half-step velocities, as the viscous ones), and the accelerations and sums that depend on
    /// them; nothing without friction.
    ///
    /// # Panics
    /// If `forces` does not hold one force per particle and wall.
    pub fn restore_friction_forces(&mut self, forces: Vec<Point<D>>) {
        if let Some(contact) = self.contact.as_mut().filter(|c| c.has_friction()) {
            assert_eq!(
                forces.len(),
                contact.friction.len(),
                "one force per particle and wall"
            );
            contact.friction = forces;
            self.accelerations();
            self.sums = self.node_sums();
        }
    }

    /// The wave speed of the CFL condition, `c = √(c_d² + c_hg² + c_c²)`: the fastest
    /// dilatational one of the materials, `c_d = max_m √((λ_m + 2μ_m)/ρ₀_m)`; the one of the
    /// hourglass control `c_hg = h ω_hg / 2`, from the bound `ω_hg` of
    /// [`Formulation::hourglass_frequency`] ([`crate::stability`]); and the one of the contact
    /// and wall penalty springs, `c_c = h ω_c / 2` with `ω_c` of [`Contact::frequency`]. The
    /// leapfrog is stable for `Δt < 2/ω`, and `c = h ω / 2` turns that into a CFL condition.
    /// `c = c_d` exactly without the control and without contact.
    pub fn wave_speed(&self) -> f64 {
        let h = self.settings.spacing;
        let hourglass = 0.5 * h * self.formulation.hourglass_frequency();
        let contact = 0.5 * h * self.contact_frequency;
        let materials = self.formulation.materials();
        materials.wave_speed().hypot(hourglass).hypot(contact)
    }

    /// The next time step: fixed, or `cfl · h / (c + max_i |v_i|)` with `c` the
    /// [`wave_speed`](Self::wave_speed).
    pub fn time_step(&self) -> f64 {
        self.settings.time_step.unwrap_or_else(|| {
            self.settings.cfl * self.settings.spacing / (self.wave_speed() + self.sums.speed)
        })
    }

    /// Advances one step of `Δt` = [`time_step`](Self::time_step): half kick, drift, forces,
    /// half kick. Damping is integrated semi-implicitly. A prescribed component takes its value
    /// `v̂(t + Δt/2)` for the drift and `v̂(t + Δt)` after the second kick, so its position
    /// follows `x(t + Δt) = x(t) + Δt v̂(t + Δt/2)`, the midpoint rule of `∫ v̂ dt` (exact when
    /// `v̂` is linear in `t` over the step); its reaction's power enters the work as before.
    ///
    /// # Errors
    /// [`DynamicsError`] when the new state is not finite, inverted, out of bounds or its energy
    /// exploded; the state is then the failed one (callers keep their last good output).
    pub fn step(&mut self) -> Result<(), DynamicsError> {
        let dt = self.time_step();
        let damping = self.settings.damping;
        let kinetic_before = self.sums.kinetic;
        let (positions, velocities) = (&mut self.state.positions, &mut self.state.velocities);
        let (acceleration, prescribed) = (&self.acceleration, &self.prescribed);
        let values = prescribed.values_at(self.state.time + 0.5 * dt);
        positions
            .par_iter_mut()
            .zip(velocities.par_iter_mut())
            .zip(self.previous.par_iter_mut())
            .enumerate()
            .for_each(|(i, ((x, v), previous))| {
                *previous = *x;
                *v = *v * (1.0 - 0.5 * damping * dt) + acceleration[i] * (0.5 * dt);
                prescribed.apply(i, v, &values);
                *x += *v * dt;
            });
        self.evaluate(dt);
        let (velocities, acceleration) = (&mut self.state.velocities, &self.acceleration);
        let prescribed = &self.prescribed;
        let values = prescribed.values_at(self.state.time + dt);
        velocities.par_iter_mut().enumerate().for_each(|(i, v)| {
            *v = (*v + acceleration[i] * (0.5 * dt)) / (1.0 + 0.5 * damping * dt);
            prescribed.apply(i, v, &values);
        });
        self.state.time += dt;
        self.state.step += 1;
        let before = self.sums;
        self.sums = self.node_sums();
        // The reactions' power (trapezoidal rule) and, exactly, the kinetic energy the prescribed
        // components gain when their velocity changes with time.
        self.energies.external_work += 0.5 * dt * (before.power + self.sums.power)
            + (self.sums.prescribed_kinetic - before.prescribed_kinetic);
        self.energies.dissipated += dt * damping * (kinetic_before + self.sums.kinetic)
            - 0.5 * dt * (before.friction_power + self.sums.friction_power);
        self.energies.kinetic = self.sums.kinetic;
        self.energies.stored = self.sums.stored;
        self.energies.plastic_work = self.sums.plastic_work;
        self.check()
    }

    /// `K = ½ Σ m_i |v_i|²`.
    pub fn kinetic_energy(&self) -> f64 {
        self.sums.kinetic
    }

    /// Displacements `u_i = x_i − X_i`.
    pub fn displacements(&self) -> Vec<Point<D>> {
        self.state
            .positions
            .iter()
            .zip(self.formulation.reference())
            .map(|(x, r)| x - r)
            .collect()
    }

    /// The force that the prescribed velocities exert on the body, per node (zero elsewhere):
    /// on a prescribed component, minus the internal, viscous and external forces there. It
    /// leaves out contact forces on prescribed particles and, while a prescribed velocity
    /// changes in time, the inertia `m dv̂/dt` of the particle (the energy balance counts that
    /// kinetic energy separately).
    pub fn reactions(&self) -> Vec<Point<D>> {
        (0..self.len()).map(|i| self.reaction(i)).collect()
    }

    fn reaction(&self, i: usize) -> Point<D> {
        let mut r = Point::<D>::zeros();
        for c in 0..D {
            if self.prescribed.is_prescribed(i, c) {
                r[c] = -(self.formulation.forces()[i][c] + self.external[i][c]);
                if let Some(viscosity) = &self.viscosity {
                    r[c] -= viscosity.force[i][c];
                }
            }
        }
        r
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.state.positions.len()
    }

    /// Whether there is no particle.
    pub fn is_empty(&self) -> bool {
        self.state.positions.is_empty()
    }

    /// `F_i` of the current state.
    pub fn deformation(&self) -> &[crate::material::Tensor<D>] {
        self.formulation.deformation()
    }

    /// The plastic state of every particle now (`None` for an elastic body).
    pub fn plastic_states(&self) -> Option<&[crate::plasticity::PlasticState]> {
        self.formulation.plastic_states()
    }

    /// The largest overlap of a particle with a wall now (its centre closer to the wall than
    /// the contact distance by this much; 0 without walls).
    pub fn wall_overlap(&self) -> f64 {
        self.sums.wall_overlap
    }

    /// The smallest distance between two interacting particles now.
    pub fn min_pair_distance(&self) -> f64 {
        self.formulation.min_pair_distance(&self.state.positions)
    }

    /// Internal, contact and viscous forces at the current positions, reached by a drift of `dt`
    /// (the viscous ones with the current velocities: the half-step ones within a step), then
    /// the [`accelerations`](Self::accelerations).
    fn evaluate(&mut self, dt: f64) {
        self.formulation
            .evaluate(&self.state.positions, &self.state.velocities, dt);
        if let Some(contact) = &mut self.contact {
            contact.evaluate(&self.state.positions);
        }
        if let Some(viscosity) = &mut self.viscosity {
            let formulation = &self.formulation;
            viscosity.evaluate(
                &self.state.positions,
                &self.state.velocities,
                formulation.masses(),
                formulation.deformation(),
            );
        }
        self.accelerations();
        self.friction(if dt > 0.0 { dt } else { self.time_step() });
    }

    /// The walls' friction ([`Contact::evaluate_friction`]) over a step `Δt`, on the velocities
    /// `v_i + Δt a_i` the particles would reach without it (the accelerations of the other forces),
    /// so that it stops a sliding particle within the step and holds a particle that sticks;
    /// then the accelerations with it. Nothing when no wall has friction.
    fn friction(&mut self, dt: f64) {
        let Some(contact) = self.contact.as_mut().filter(|c| c.has_friction()) else {
            return;
        };
        let (x, v, a) = (
            &self.state.positions,
            &self.state.velocities,
            &self.acceleration,
        );
        contact.evaluate_friction(x, |i| v[i] + a[i] * dt, self.formulation.masses(), dt);
        self.accelerations();
    }

    /// `a_i = (f_i + f_i^contact + f_i^visc + f_i^ext)/m_i` from the forces of the last
    /// evaluation (zero on prescribed components).
    fn accelerations(&mut self) {
        let formulation = &self.formulation;
        let (forces, external, masses) =
            (formulation.forces(), &self.external, formulation.masses());
        let contact = self.contact.as_ref();
        let viscous = self.viscosity.as_ref().map(|v| v.force.as_slice());
        let prescribed = &self.prescribed;
        self.acceleration
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, a)| {
                let mut total = forces[i] + external[i];
                if let Some(contact) = contact {
                    total += contact.force[i];
                    if contact.has_friction() {
                        total += contact.friction_on(i);
                    }
                }
                if let Some(viscous) = viscous {
                    total += viscous[i];
                }
                *a = total / masses[i];
                for c in 0..D {
                    if prescribed.is_prescribed(i, c) {
                        a[c] = 0.0;
                    }
                }
            });
    }
}
