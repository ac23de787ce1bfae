//! [`Problem`]: everything a dynamics run needs besides its discretised cloud — the materials,
//! the formulation and its stabilisation, the conditions on node sets, the initial velocity,
//! contact, probes and the time-integration numerics — and [`Problem::start`] /
//! [`Problem::resume`], which make a [`Run`] of a discretisation.
//!
//! Every physical scale is decided here, once: the hourglass modulus is `G_i = c_hg μ_i` in every
//! formulation (`μ` of each particle's material), the contact distance and stiffness are given
//! relative to the finest spacing `h` and to `E h^{d−2}` (`E` of each particle's material, a
//! pair taking the softer), and the CFL length is the finest spacing of the cloud.

mod conditions;
mod initial;
pub mod parts;

pub use conditions::{loads, reaction_sets, Action, Condition, NodeSet};
pub use initial::InitialVelocity;
pub use parts::Part;

use nodal_core::cloud::PointCloud;
use nodal_core::discretise::Discretisation;
use nodal_core::kernel::Kernel;
use nodal_core::neighbours::Neighbours;
use nodal_core::operator::GradientKind;
use nodal_core::Point;
use thiserror::Error;

use crate::body::Body;
use crate::contact::Contact;
use crate::formulation::{Formulation, TotalLagrangian};
use crate::material::Material;
use crate::materials::Materials;
use crate::probe::{Probe, Quantity};
use crate::run::{History, Run, Schedule};
use crate::simulation::{Saved, Settings, Simulation};
use crate::updated::{UpdatedLagrangian, UpdatedOptions};
use crate::updated_reference::{UpdatedReference, UpdatedReferenceOptions};
use crate::viscosity::{ArtificialViscosity, ViscosityCoefficients};
use crate::walls::Wall;

/// How the motion makes internal forces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum FormulationChoice {
    /// The reference configuration's (corrected) operators, built once ([`TotalLagrangian`]).
    #[default]
    TotalLagrangian,
    /// Operators of the current configuration and `F` integrated in time
    /// ([`UpdatedLagrangian`]); the reference discretisation gives volumes and boundary terms
    /// only.
    UpdatedLagrangian {
        /// `Sph` or `Rsph1`, rebuilt on the current positions.
        gradient: GradientKind,
        /// Extra search radius over the support, relative to it.
        skin: f64,
        /// The uniform pressure `P_u` (pressure units; 0 turns it off).
        uniform_pressure: f64,
        /// Monaghan–Gray artificial stress `(ε, n)`.
        artificial_stress: Option<(f64, f64)>,
    },
    /// The reference configuration's operators, rebuilt on the current positions when their
    /// stencils have stretched by `update_strain` ([`UpdatedReference`]).
    UpdatedReference {
        /// The Green strain of the stencils that moves the reference.
        update_strain: f64,
        /// The uniform pressure `P_u` (pressure units; 0 turns it off).
        uniform_pressure: f64,
    },
}

impl FormulationChoice {
    /// Checks the choice: the updated Lagrangian rebuilds `"sph"` or `"rsph1"` on the current
    /// positions and no other gradient.
    ///
    /// # Errors
    /// [`SetupError::Gradient`] otherwise.
    pub fn check(&self) -> Result<(), SetupError> {
        match self {
            Self::UpdatedLagrangian { gradient, .. }
                if !matches!(gradient, GradientKind::Sph | GradientKind::Rsph1) =>
            {
                Err(SetupError::Gradient(*gradient))
            }
            _ => Ok(()),
        }
    }

    /// The default hourglass coefficient `c_hg` of the formulation: 0.05, and 0.5 for the
    /// updated reference. Each update takes the positions it finds, particle-scale modes
    /// included, as the next reference, so the modes that the control lets through are frozen
    /// into the stencils and pile up from one update to the next: at 0.05 a plate with a hole on
    /// a cloud of h = 0.005 lets horizontal neighbours at the hole close to 0.34 h where a
    /// finite-element solution stretches them by 1.53 (`docs/validation.md`, "The updated
    /// reference"); from 0.5 its pair stretches agree with the finite elements to 1 %.
    pub fn default_hourglass(&self) -> f64 {
        match self {
            Self::UpdatedReference { .. } => 0.5,
            Self::TotalLagrangian | Self::UpdatedLagrangian { .. } => 0.05,
        }
    }
}

/// The contact penalty between bodies, relative to the cloud: distance `d = d_r h`, stiffness
/// `k_i = k_r E_i h^{d−2}` of each particle (`h` the finest spacing, `E_i` Young's modulus of
/// its material; a pair takes the smaller).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactScale {
    /// `d_r`.
    pub distance: f64,
    /// `k_r`.
    pub stiffness: f64,
}

impl ContactScale {
    /// `d_r = 1`, `k_r = 1`: the scale of the walls of a problem without contact between
    /// bodies.
    pub const DEFAULT: Self = Self {
        distance: 1.0,
        stiffness: 1.0,
    };
}

/// A probe to place: the particle nearest `position` in the reference configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeSpec<const D: usize> {
    /// Its name.
    pub name: String,
    /// Where, in the reference configuration.
    pub position: Point<D>,
    /// What its signal reads.
    pub quantity: Quantity,
    /// Which component.
    pub component: usize,
}

/// The time-integration numerics that do not depend on the cloud.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Numerics<const D: usize> {
    /// CFL number of `Δt = cfl · h / (c + max|v|)`.
    pub cfl: f64,
    /// A fixed time step instead of the CFL condition.
    pub time_step: Option<f64>,
    /// Mass-proportional damping `ζ` (1/time).
    pub damping: f64,
    /// Energy blow-up factor ([`Settings::energy_limit`]).
    pub energy_limit: f64,
    /// A box no particle may leave.
    pub bounds: Option<(Point<D>, Point<D>)>,
}

impl<const D: usize> Default for Numerics<D> {
    /// `cfl = 0.4`, no damping, energy limit 100, no bounds (the case-file defaults).
    fn default() -> Self {
        Self {
            cfl: 0.4,
            time_step: None,
            damping: 0.0,
            energy_limit: 100.0,
            bounds: None,
        }
    }
}

/// A dynamics problem on a body: what [`start`](Self::start) turns into a [`Run`].
#[derive(Clone, Debug, PartialEq)]
pub struct Problem<const D: usize> {
    /// The material of the particles that no part holds.
    pub material: Material,
    /// Parts with their own material and initial velocity, in priority order (a particle in
    /// several takes the first's).
    pub parts: Vec<Part>,
    /// The formulation.
    pub formulation: FormulationChoice,
    /// The hourglass coefficient `c_hg` (`G_i = c_hg μ_i` of each particle's material, every
    /// formulation; 0 turns it off).
    pub hourglass: f64,
    /// Body acceleration `g`.
    pub gravity: Point<D>,
    /// Boundary conditions, in priority order.
    pub conditions: Vec<Condition<D>>,
    /// `v(0)` of the particles whose part gives none.
    pub initial_velocity: InitialVelocity,
    /// Contact between the bodies of the cloud (its connected parts), if any.
    pub contact: Option<ContactScale>,
    /// Rigid walls (with the penalty of `contact`, or its default scale without it).
    pub walls: Vec<Wall<D>>,
    /// Monaghan–Gingold artificial viscosity `(α, β)`, if any.
    pub artificial_viscosity: Option<ViscosityCoefficients>,
    /// Probes.
    pub probes: Vec<ProbeSpec<D>>,
    /// Time-integration numerics.
    pub numerics: Numerics<D>,
    /// The run's end time and its number of frames.
    pub schedule: Schedule,
}

impl<const D: usize> Problem<D> {
    /// A total-Lagrangian problem of `material` with `c_hg = 0.05`, at rest, with no
    /// condition, no probe, the default [`Numerics`], to `end_time` with 50 frames.
    pub fn new(material: Material, end_time: f64) -> Self {
        Self {
            material,
            parts: Vec::new(),
            formulation: FormulationChoice::TotalLagrangian,
            hourglass: 0.05,
            gravity: Point::<D>::zeros(),
            conditions: Vec::new(),
            initial_velocity: InitialVelocity::Rest,
            contact: None,
            walls: Vec::new(),
            artificial_viscosity: None,
            probes: Vec::new(),
            numerics: Numerics::default(),
            schedule: Schedule {
                end_time,
                frames: 50,
            },
        }
    }

    /// The run of this problem on `cloud` discretised as `disc` with `kernel`, at `t = 0`,
    /// its history holding the first row. The run takes the operators over (its body holds the
    /// stencils and the gradient, the rest is dropped once its pairs are built), so the set-up
    /// never holds two copies of the pairs; clone `disc` first to keep it.
    ///
    /// # Errors
    /// [`SetupError`] when the formulation is not usable ([`FormulationChoice::check`]), a
    /// condition selects nothing or a probe lies in an empty cloud.
    pub fn start(
        &self,
        cloud: &PointCloud<D>,
        disc: Discretisation<D>,
        kernel: &Kernel<D>,
    ) -> Result<Run<D>, SetupError> {
        let parts = self.parts(cloud, disc)?;
        let velocities =
            parts::initial_velocities(&self.initial_velocity, &self.parts, &parts.body.reference);
        let reference = parts.body.reference.clone();
        let formulation = self.formulation(parts.body, parts.materials, kernel, parts.spacing);
        let simulation = self.with_viscosity(
            Simulation::new(
                formulation,
                parts.contact,
                &parts.loads,
                parts.settings,
                velocities,
            ),
            parts.viscosity_stencils,
            kernel,
            parts.spacing,
        );
        let probes = self.place_probes(&reference, parts.spacing)?;
        Ok(Run::new(
            simulation,
            probes,
            reaction_sets(&self.conditions),
            self.schedule,
            parts.spacing,
        ))
    }

    /// The run of this problem continued from a saved one: `saved` the simulation's state,
    /// `history`, `probes` and `frame` the run's (as [`Run`] exposes them), and the viscous
    /// forces of the saved step when the run had a viscosity (`None` recomputes them with the
    /// saved velocities, which does not continue bit for bit).
    ///
    /// # Errors
    /// [`SetupError`] as [`start`](Self::start), [`SetupError::PastTheEnd`] when the saved run
    /// is past this problem's end time (a later end time extends the run), and
    /// [`SetupError::Mismatch`] when the saved state does not fit the cloud or the probes.
    pub fn resume(
        &self,
        cloud: &PointCloud<D>,
        disc: Discretisation<D>,
        kernel: &Kernel<D>,
        saved: Resumed<D>,
    ) -> Result<Run<D>, SetupError> {
        let parts = self.parts(cloud, disc)?;
        let n = parts.body.len();
        if saved.state.state.positions.len() != n || saved.state.state.velocities.len() != n {
            return Err(SetupError::Mismatch(format!(
                "holds {} particles; the cloud has {n}",
                saved.state.state.positions.len()
            )));
        }
        let placed = self.place_probes(&parts.body.reference, parts.spacing)?;
        let same = |a: &Probe, b: &Probe| {
            (a.particle, a.quantity, a.component, &a.name)
                == (b.particle, b.quantity, b.component, &b.name)
        };
        if saved.probes.len() != placed.len()
            || saved.probes.iter().zip(&placed).any(|(a, b)| !same(a, b))
        {
            return Err(SetupError::Mismatch(
                "its probes do not match the problem's".into(),
            ));
        }
        let formulation = self.formulation(parts.body, parts.materials, kernel, parts.spacing);
        // A plastic body needs the plastic states of every particle; a saved run with more
        // history than the formulation keeps was another formulation's or material's.
        let (expected, found) = (
            formulation.state_variables().len(),
            saved.state.variables.len(),
        );
        if found != expected && (formulation.plastic_states().is_some() || found > expected) {
            return Err(SetupError::Mismatch(format!(
                "holds {found} history values where this problem's formulation and materials \
                 keep {expected} (was the formulation, the material or its plasticity changed?)"
            )));
        }
        let mut simulation = self.with_viscosity(
            Simulation::resume(
                formulation,
                parts.contact,
                &parts.loads,
                parts.settings,
                saved.state,
            ),
            parts.viscosity_stencils,
            kernel,
            parts.spacing,
        );
        // A run ends within a step past its end time: only a saved time a whole step or more
        // past this end cannot be this problem's run.
        let time = simulation.state.time;
        if time >= self.schedule.end_time + simulation.time_step() {
            return Err(SetupError::PastTheEnd {
                time,
                end_time: self.schedule.end_time,
            });
        }
        if let Some(forces) = saved.viscous_forces {
            if forces.len() != n {
                return Err(SetupError::Mismatch(format!(
                    "holds {} viscous forces for {n} particles",
                    forces.len()
                )));
            }
            simulation.restore_viscous_forces(forces);
        }
        if let Some(forces) = saved.friction_forces {
            let expected = n * self.walls.len();
            if forces.len() != expected {
                return Err(SetupError::Mismatch(format!(
                    "holds {} wall friction forces where {n} particles on {} walls need {expected}",
                    forces.len(),
                    self.walls.len()
                )));
            }
            simulation.restore_friction_forces(forces);
        }
        Ok(Run::resumed(
            simulation,
            saved.probes,
            reaction_sets(&self.conditions),
            self.schedule,
            parts.spacing,
            saved.history,
        ))
    }

    /// Refuses, before any operator is built, what needs only the cloud to be refused: a probe
    /// off the body ([`SetupError::ProbeOutside`]). [`start`](Self::start) checks it again.
    pub fn check(&self, cloud: &PointCloud<D>) -> Result<(), SetupError> {
        self.place_probes(&cloud.points, finest_spacing(cloud))
            .map(drop)
    }

    /// What both [`start`](Self::start) and [`resume`](Self::resume) build first.
    fn parts(
        &self,
        cloud: &PointCloud<D>,
        disc: Discretisation<D>,
    ) -> Result<Parts<D>, SetupError> {
        let materials = parts::materials(self.material, &self.parts, cloud.len())?;
        let loads = loads(&disc, &self.conditions, self.gravity)?;
        let spacing = finest_spacing(cloud);
        let n = &self.numerics;
        let settings = Settings {
            spacing,
            cfl: n.cfl,
            time_step: n.time_step,
            damping: n.damping,
            energy_limit: n.energy_limit,
            bounds: n.bounds,
        };
        let with_walls = !self.walls.is_empty();
        let contact = (self.contact.is_some() || with_walls).then(|| {
            let scale = self.contact.unwrap_or(ContactScale::DEFAULT);
            let stiffness = (0..materials.len())
                .map(|i| scale.stiffness * materials.at(i).young() * spacing.powi(D as i32 - 2))
                .collect();
            let contact = Contact::new(disc.bodies.of.clone(), scale.distance * spacing, stiffness)
                .with_walls(self.walls.clone());
            if self.contact.is_some() {
                contact
            } else {
                contact.walls_only()
            }
        });
        let viscosity_stencils = self
            .artificial_viscosity
            .is_some()
            .then(|| disc.neighbours.clone());
        let body = Body::from_discretisation(cloud.points.clone(), disc, &materials);
        Ok(Parts {
            body,
            viscosity_stencils,
            materials,
            loads,
            settings,
            contact,
            spacing,
        })
    }

    fn formulation(
        &self,
        body: Body<D>,
        materials: Materials,
        kernel: &Kernel<D>,
        spacing: f64,
    ) -> Box<dyn Formulation<D>> {
        match self.formulation {
            FormulationChoice::TotalLagrangian => {
                Box::new(TotalLagrangian::new(body, materials, self.hourglass))
            }
            FormulationChoice::UpdatedReference {
                update_strain,
                uniform_pressure,
            } => Box::new(UpdatedReference::new(
                body,
                materials,
                *kernel,
                UpdatedReferenceOptions {
                    update_strain,
                    uniform_pressure,
                    hourglass: self.hourglass,
                },
            )),
            FormulationChoice::UpdatedLagrangian {
                gradient,
                skin,
                uniform_pressure,
                artificial_stress,
            } => Box::new(UpdatedLagrangian::new(
                body.reference,
                body.volumes,
                materials,
                *kernel,
                UpdatedOptions {
                    gradient,
                    skin,
                    uniform_pressure,
                    artificial_stress,
                    hourglass: self.hourglass,
                    spacing,
                },
            )),
        }
    }

    /// The artificial viscosity on the reference stencils, `∇W` at the current positions.
    fn with_viscosity(
        &self,
        simulation: Simulation<D>,
        stencils: Option<Neighbours>,
        kernel: &Kernel<D>,
        spacing: f64,
    ) -> Simulation<D> {
        match (self.artificial_viscosity, stencils) {
            (Some(coefficients), Some(stencils)) => {
                let viscosity = ArtificialViscosity::new(
                    coefficients,
                    stencils,
                    *kernel,
                    spacing,
                    simulation.formulation.materials(),
                );
                simulation.with_viscosity(viscosity)
            }
            _ => simulation,
        }
    }

    /// The probes on their nearest particles; a probe farther than `spacing` from every
    /// particle is refused ([`SetupError::ProbeOutside`]): it would follow a particle it is not on.
    fn place_probes(&self, reference: &[Point<D>], spacing: f64) -> Result<Vec<Probe>, SetupError> {
        if !self.probes.is_empty() && reference.is_empty() {
            return Err(SetupError::Mismatch("probes need particles".into()));
        }
        self.probes
            .iter()
            .enumerate()
            .map(|(index, p)| {
                let probe =
                    Probe::nearest(&p.name, &p.position, reference, p.quantity, p.component);
                let distance = (reference[probe.particle] - p.position).norm();
                // One spacing exactly (a probe on the lattice line past the last particle)
                // passes whatever the rounding.
                if distance > spacing * (1.0 + 1e-9) {
                    return Err(SetupError::ProbeOutside {
                        index,
                        distance,
                        spacing,
                    });
                }
                Ok(probe)
            })
            .collect()
    }
}

/// The CFL length: the finest spacing of the cloud (graded clouds have several).
fn finest_spacing<const D: usize>(cloud: &PointCloud<D>) -> f64 {
    cloud.node_spacing.as_ref().map_or(cloud.spacing, |h| {
        h.iter().copied().fold(f64::INFINITY, f64::min)
    })
}

/// What [`Problem::resume`] continues from.
#[derive(Clone, Debug, PartialEq)]
pub struct Resumed<const D: usize> {
    /// The simulation's saved state.
    pub state: Saved<D>,
    /// The tables and balances so far.
    pub history: History,
    /// The probes' state.
    pub probes: Vec<Probe>,
    /// The artificial viscosity's forces at the saved step, if saved.
    pub viscous_forces: Option<Vec<Point<D>>>,
    /// The walls' friction forces at the saved step (one per particle and wall), if saved.
    pub friction_forces: Option<Vec<Point<D>>>,
}

struct Parts<const D: usize> {
    body: Body<D>,
    /// The reference stencils of the artificial viscosity, when the problem has one.
    viscosity_stencils: Option<Neighbours>,
    materials: Materials,
    loads: crate::loads::Loads<D>,
    settings: Settings<D>,
    contact: Option<Contact<D>>,
    spacing: f64,
}

/// Why a problem cannot make a run.
#[derive(Clone, Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum SetupError {
    /// A condition selects no node (a traction or stress: no node with a boundary term).
    #[error("condition {index} ({}) holds no particle{}", region.as_deref().unwrap_or("the whole body"), if *on_boundary { " on the boundary" } else { "" })]
    EmptyCondition {
        /// The condition's index.
        index: usize,
        /// Its node set's name.
        region: Option<String>,
        /// Whether it needed boundary nodes (a traction or a stress).
        on_boundary: bool,
    },
    /// Dynamics needs boundary terms at nodes, not embedded boundary points.
    #[error(
        "dynamics needs boundary terms at nodes; the discretisation has embedded boundary points"
    )]
    BoundaryPoints,
    /// The updated Lagrangian takes `Sph` or `Rsph1` only.
    #[error("the updated-Lagrangian formulation uses \"sph\" or \"rsph1\", not {:?}", .0.name())]
    Gradient(GradientKind),
    /// A saved run is past the problem's end time (a restart can only go on).
    #[error("the saved run is at t = {time}, past the end time {end_time}")]
    PastTheEnd {
        /// The saved run's time.
        time: f64,
        /// The problem's end time.
        end_time: f64,
    },
    /// A part holds a node past the particles of the cloud.
    #[error("part {index} holds node {node}; the cloud has {particles} particles")]
    PartNode {
        /// The part's index.
        index: usize,
        /// The node.
        node: usize,
        /// The number of particles.
        particles: usize,
    },
    /// A saved run does not fit the problem.
    #[error("the saved run does not fit: {0}")]
    Mismatch(String),
    /// A probe lies farther than the spacing from every particle.
    #[error(
        "probe {index} is {distance} from the nearest particle, more than the spacing {spacing}"
    )]
    ProbeOutside {
        /// The probe's index.
        index: usize,
        /// Its distance to the nearest particle.
        distance: f64,
        /// The finest spacing `h`.
        spacing: f64,
    },
}
