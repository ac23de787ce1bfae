//! Problem `"dynamics"`: a total-Lagrangian body built from the cloud's operators in the
//! reference configuration, advanced to `dynamics.end_time`, with frames at regular times,
//! `energy.csv`, `probes.csv` and the metrics of `summary.json`.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;
use std::time::Instant;

use anyhow::Context;
use nodal_core::cloud::{CloudSpec, PointCloud};
use nodal_core::discretise::{discretise, BoundaryChoice, BoundaryModel, Discretisation};
use nodal_core::expression::Expression;
use nodal_core::geometry::Sdf;
use nodal_core::kernel::Kernel;
use nodal_core::volume::{Dim, VoronoiCellsIn};
use nodal_core::Point;
use nodal_dynamics::{
    cantilever_bending, cauchy_stress, ArtificialViscosity, Body, Contact, Formulation, Loads,
    PrescribedVelocity, Probe, Quantity, Settings as Numerics, Simulation, Tensor, TotalLagrangian,
    UpdatedLagrangian, UpdatedOptions,
};
use nodal_elliptic::voigt_pairs;

use super::checkpoint::{Checkpoint, History, CHECKPOINT};
use super::Evaluation;
use crate::case::schema::{ConditionKind, FormulationName, ProbeQuantity};
use crate::case::settings_dynamics::{DynamicsSettings, InitialVelocity};
use crate::case::{CaseFile, Settings};
use crate::error::Interrupted;
use crate::io::series::Series;
use crate::io::summary::Metrics;
use crate::io::table::write_table;
use crate::io::vtk::{coordinates, write_frame, Field};
use crate::progress::Progress;
use crate::run::write_resolved_case;

/// Ticks of the progress bar over the simulated time.
pub const PROGRESS_TICKS: u64 = 200;

/// Rows of `energy.csv` and `probes.csv`, at most (the metrics use every step).
const TABLE_ROWS: f64 = 5000.0;

/// What a dynamics run starts from: the reference cloud and how to discretise it.
pub struct Input<'a, const D: usize> {
    /// The reference cloud.
    pub cloud: &'a PointCloud<D>,
    /// Its lattice spec, if generated.
    pub spec: Option<&'a CloudSpec>,
    /// The kernel.
    pub kernel: &'a Kernel<D>,
    /// The body's domain.
    pub domain: &'a dyn Sdf<D>,
    /// Region flags per node.
    pub flags: &'a [(String, Vec<u8>)],
    /// The case (written to `case.resolved.toml` when the output directory is created).
    pub case: &'a CaseFile,
    /// Continue from `checkpoint.json` in the output directory.
    pub restart: bool,
}

/// Set by Ctrl-C: the run finishes its step, writes a frame and a checkpoint, and stops.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

fn install_interrupt_handler(progress: &Progress) {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        if let Err(e) = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst)) {
            progress.warn(&format!("Ctrl-C will not save a checkpoint: {e}"));
        }
    });
}

/// Runs the case from `input`, writing into `directory` (created here), or continues it from
/// the checkpoint in `directory`.
pub fn run<const D: usize>(
    input: &Input<'_, D>,
    settings: &Settings,
    directory: &Path,
    progress: &Progress,
) -> anyhow::Result<Evaluation>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let Input {
        cloud,
        spec,
        kernel,
        domain,
        flags,
        case,
        restart,
    } = *input;
    let start = Instant::now();
    let dynamics = settings.dynamics.as_ref().expect("checked by Settings");
    let mut operators = settings.operators.spec(settings.search);
    operators.boundary = BoundaryChoice::Nodes;
    if dynamics.formulation == FormulationName::UpdatedLagrangian {
        // The reference operators give the volumes and the boundary terms only.
        operators.correction = nodal_core::discretise::CorrectionChoice::None;
    }
    let disc = discretise(cloud, spec, kernel, domain, &operators)?;
    let mut timings: Vec<(String, f64)> = disc
        .timings
        .iter()
        .map(|(s, t)| (s.to_string(), *t))
        .collect();
    let body = Body::from_discretisation(cloud.points.clone(), &disc, dynamics.material.density);
    let loads = loads(&body, &disc, dynamics, flags, cloud.spacing)?;
    // The CFL length is the finest spacing of the cloud (graded clouds have several).
    let finest = cloud.node_spacing.as_ref().map_or(cloud.spacing, |h| {
        h.iter().copied().fold(f64::INFINITY, f64::min)
    });
    let numerics = Numerics {
        spacing: finest,
        cfl: dynamics.cfl,
        time_step: dynamics.time_step,
        damping: dynamics.damping,
        energy_limit: dynamics.energy_limit,
        bounds: dynamics.bounds.as_ref().map(|(a, b)| (point(a), point(b))),
    };
    let mut probes: Vec<Probe> = dynamics
        .probes
        .iter()
        .map(|p| {
            let quantity = match p.quantity {
                ProbeQuantity::Displacement => Quantity::Displacement,
                ProbeQuantity::Velocity => Quantity::Velocity,
            };
            Probe::nearest(
                &p.name,
                &point(&p.position),
                &body.reference,
                quantity,
                p.component,
            )
        })
        .collect();
    let formulation = |body: Body<D>| -> Box<dyn Formulation<D>> {
        match dynamics.formulation {
            FormulationName::TotalLagrangian => Box::new(TotalLagrangian::new(
                body,
                dynamics.material,
                dynamics.hourglass,
            )),
            FormulationName::UpdatedLagrangian => Box::new(UpdatedLagrangian::new(
                body.reference,
                body.volumes,
                dynamics.material,
                *kernel,
                UpdatedOptions {
                    gradient: operators.gradient,
                    skin: dynamics.skin,
                    uniform_pressure: dynamics.uniform_pressure,
                    artificial_stress: dynamics.artificial_stress,
                    hourglass: dynamics.hourglass * dynamics.material.mu,
                    spacing: finest,
                },
            )),
        }
    };
    let body_of = &disc.bodies.of;
    let body_count = disc.bodies.count;
    let contact = dynamics.contact.map(|(distance, stiffness)| {
        let young = dynamics.material.mu
            * (3.0 * dynamics.material.lambda + 2.0 * dynamics.material.mu)
            / (dynamics.material.lambda + dynamics.material.mu);
        Contact::new(
            body_of.clone(),
            distance * finest,
            stiffness * young * finest.powi(D as i32 - 2),
        )
    });
    // The artificial viscosity on the reference stencils, ∇W at the current positions.
    let viscous = |simulation: Simulation<D>| match dynamics.artificial_viscosity {
        Some(coefficients) => simulation.with_viscosity(ArtificialViscosity::new(
            coefficients,
            disc.neighbours.clone(),
            *kernel,
            finest,
            dynamics.material.wave_speed(),
            dynamics.material.density,
        )),
        None => simulation,
    };
    let end_time = dynamics.end_time;
    let mut output_seconds = 0.0;
    let mut write_scheduled = |simulation: &Simulation<D>, file: &str, series: &mut Series| {
        let clock = Instant::now();
        write_frame(
            &directory.join(file),
            &settings.name,
            coordinates(&simulation.state.positions),
            frame_fields(simulation, cloud, &disc, flags),
        )?;
        series
            .push(simulation.state.time, file)
            .with_context(|| format!("cannot write {}", series.path().display()))?;
        output_seconds += clock.elapsed().as_secs_f64();
        anyhow::Ok(())
    };
    let regions = reaction_regions(dynamics, flags);
    let frame_file = |k: usize| format!("{}_{k:04}.vtp", settings.name);
    let (mut simulation, mut series, mut history, mut frame) = if restart {
        let saved = Checkpoint::read(directory)?;
        if saved.dimension != D || saved.positions.len() != D * body.len() {
            return Err(crate::error::InputError::file(
                &directory.join(CHECKPOINT),
                format!(
                    "holds {} particles in {}D; the case has {} in {D}D",
                    saved.positions.len() / saved.dimension.max(1),
                    saved.dimension,
                    body.len()
                ),
            )
            .into());
        }
        if saved.probes.len() != probes.len()
            || saved
                .probes
                .iter()
                .zip(&probes)
                .any(|(r, p)| r.particle != p.particle)
        {
            return Err(crate::error::InputError::file(
                &directory.join(CHECKPOINT),
                "its probes do not match the case's [[probes]]",
            )
            .into());
        }
        for (record, probe) in saved.probes.iter().zip(&mut probes) {
            record.restore(probe);
        }
        let mut simulation = viscous(Simulation::resume(
            formulation(body),
            dynamics.material,
            contact.clone(),
            &loads,
            numerics,
            saved.saved(),
        ));
        match (saved.viscous_forces::<D>(), simulation.viscous_forces()) {
            (Some(forces), Some(_)) => simulation.restore_viscous_forces(forces),
            (None, Some(_)) => progress.warn(&format!(
                "{} holds no artificial-viscosity forces (its run had no \
                 dynamics.artificial_viscosity, or an older nodal wrote it): they are recomputed \
                 with the saved velocities, so the run will not equal an uninterrupted one bit \
                 for bit",
                directory.join(CHECKPOINT).display()
            )),
            _ => {}
        }
        let series = Series::resume(directory, &settings.name, saved.series.clone());
        (simulation, series, saved.history, saved.frame)
    } else {
        let velocities = initial_velocities(&body.reference, &dynamics.initial_velocity);
        let simulation = viscous(Simulation::new(
            formulation(body),
            dynamics.material,
            contact.clone(),
            &loads,
            numerics,
            velocities,
        ));
        std::fs::create_dir_all(directory)
            .with_context(|| format!("cannot create {}", directory.display()))?;
        write_resolved_case(case, directory)?;
        let mut series = Series::new(directory, &settings.name);
        let stride = ((end_time / simulation.time_step()) / TABLE_ROWS)
            .ceil()
            .max(1.0) as u64;
        let mut history = History {
            stride,
            ..History::default()
        };
        record(&mut history, &simulation, &mut probes, &regions, true);
        write_scheduled(&simulation, &frame_file(0), &mut series)?;
        checkpoint(&simulation, 0, &series, &history, &probes, directory)?;
        (simulation, series, history, 0)
    };
    timings.push(("setup".into(), start.elapsed().as_secs_f64()));
    install_interrupt_handler(progress);
    let first_step = simulation.state.step;
    let stepping = Instant::now();
    let mut ticks = 0;
    let mut failure = None;
    while simulation.state.time < end_time * (1.0 - 1e-12) {
        if let Err(e) = simulation.step() {
            failure = Some(e);
            break;
        }
        let row = simulation.state.step % history.stride == 0;
        record(&mut history, &simulation, &mut probes, &regions, row);
        let due = (simulation.state.time / end_time * dynamics.frames as f64 + 1e-9).floor();
        if due as usize > frame {
            frame = due as usize;
            write_scheduled(&simulation, &frame_file(frame), &mut series)?;
            checkpoint(&simulation, frame, &series, &history, &probes, directory)?;
        }
        if INTERRUPTED.load(Ordering::SeqCst) {
            let file = format!("{}_step{}.vtp", settings.name, simulation.state.step);
            write_scheduled(&simulation, &file, &mut series)?;
            checkpoint(&simulation, frame, &series, &history, &probes, directory)?;
            write_tables(&history, directory, &probes, &regions)?;
            return Err(Interrupted {
                message: format!(
                    "interrupted at step {}, t = {:e}: wrote {file} and {CHECKPOINT}; continue with: nodal run --restart {}",
                    simulation.state.step,
                    simulation.state.time,
                    directory.display()
                ),
            }
            .into());
        }
        let tick = ((simulation.state.time / end_time) * PROGRESS_TICKS as f64) as u64;
        while ticks < tick.min(PROGRESS_TICKS) {
            progress.advance();
            ticks += 1;
        }
    }
    let stepping_seconds = stepping.elapsed().as_secs_f64() - output_seconds;
    write_tables(&history, directory, &probes, &regions)?;
    if let Some(e) = failure {
        return Err(anyhow::anyhow!(
            "the run stopped: {e}. The last good frame is frame {frame} in {}; energy.csv and probes.csv hold the history up to the failure",
            series.path().display()
        ));
    }
    let mut metrics = metrics(&history, &simulation, &probes);
    let steps = simulation.state.step as f64;
    metrics.insert("steps".into(), steps);
    metrics.insert("end_time".into(), simulation.state.time);
    metrics.insert("time_step_mean".into(), simulation.state.time / steps);
    metrics.insert("wave_speed".into(), simulation.wave_speed());
    metrics.insert(
        "particle_steps_per_second".into(),
        simulation.len() as f64 * (simulation.state.step - first_step) as f64 / stepping_seconds,
    );
    metrics.insert(
        "min_spacing_ratio".into(),
        simulation.min_pair_distance() / finest,
    );
    metrics.insert("compat_error_l2".into(), disc.compatibility.l2);
    metrics.insert("bodies".into(), body_count as f64);
    if body_count > 1 {
        body_metrics(&mut metrics, &simulation, body_of, body_count, finest);
    }
    metrics.insert("nodes".into(), cloud.len() as f64);
    metrics.insert(
        "neighbours_mean".into(),
        disc.neighbours.pair_count() as f64 / cloud.len() as f64,
    );
    let totals = reaction_totals(&simulation, &regions);
    for ((name, _), total) in regions.iter().zip(totals) {
        for (c, axis) in ["x", "y", "z"].iter().take(D).enumerate() {
            metrics.insert(format!("reaction_{name}_{axis}"), total[c]);
        }
    }
    metrics.insert("wall_seconds".into(), start.elapsed().as_secs_f64());
    timings.push(("stepping".into(), stepping_seconds));
    timings.push(("output".into(), output_seconds));
    Ok(Evaluation {
        metrics,
        fields: Vec::new(),
        timings,
    })
}

fn point<const D: usize>(v: &[f64]) -> Point<D> {
    Point::<D>::from_iterator(v.iter().copied())
}

/// A symmetric tensor from Voigt components ([`voigt_pairs`] order).
fn voigt_tensor<const D: usize>(v: &[f64]) -> Tensor<D> {
    let mut t = Tensor::<D>::zeros();
    for (&(a, b), value) in voigt_pairs(D).iter().zip(v) {
        t[(a, b)] = *value;
        t[(b, a)] = *value;
    }
    t
}

/// The nodes of each region flagged in `flags`.
fn region_nodes(flags: &[(String, Vec<u8>)], name: &Option<String>) -> Vec<usize> {
    match name {
        None => (0..flags.first().map_or(0, |f| f.1.len())).collect(),
        Some(name) => flags
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, f)| (0..f.len()).filter(|&i| f[i] > 0).collect())
            .unwrap_or_default(),
    }
}

/// Gravity, tractions `t s_k` on the nodes of a region that carry boundary measure
/// `Γ_k = s_k n_k` (or `σ Γ_k` for a prescribed stress, exact at corners), and prescribed
/// velocities on the nodes of a region.
fn loads<const D: usize>(
    body: &Body<D>,
    disc: &Discretisation<D>,
    dynamics: &DynamicsSettings,
    flags: &[(String, Vec<u8>)],
    spacing: f64,
) -> Result<Loads<D>, crate::error::InputError> {
    let terms = match &disc.boundary {
        BoundaryModel::Nodes(b) => &b.terms,
        BoundaryModel::Points { .. } => unreachable!("dynamics uses boundary terms at nodes"),
    };
    let mut loads = Loads {
        gravity: point(&dynamics.gravity),
        ..Loads::default()
    };
    for (k, c) in dynamics.conditions.iter().enumerate() {
        let nodes = if c.region.is_none() {
            (0..body.len()).collect()
        } else {
            region_nodes(flags, &c.region)
        };
        let key = format!("boundary_conditions[{k}].region");
        match c.kind {
            ConditionKind::Velocity => {
                if nodes.is_empty() {
                    return Err(crate::error::InputError::key(
                        &key,
                        format!("{:?} holds no particle at spacing {spacing}", c.region),
                    ));
                }
                let mut velocity: [_; D] = std::array::from_fn(|_| None);
                for (slot, v) in velocity.iter_mut().zip(&c.values) {
                    slot.clone_from(v);
                }
                loads
                    .prescribed
                    .push(PrescribedVelocity { nodes, velocity });
            }
            _ => {
                // Tractions and stresses are constants (checked by the settings).
                let values: Vec<f64> = c
                    .values
                    .iter()
                    .map(|v| v.as_ref().map_or(0.0, |f| f.at(0.0)))
                    .collect();
                let loaded: Vec<usize> = nodes
                    .into_iter()
                    .filter(|&i| terms[i].norm() > 0.0)
                    .collect();
                if loaded.is_empty() {
                    return Err(crate::error::InputError::key(
                        &key,
                        format!(
                            "{:?} holds no particle on the boundary at spacing {spacing}",
                            c.region
                        ),
                    ));
                }
                for i in loaded {
                    let force = if c.kind == ConditionKind::Stress {
                        voigt_tensor::<D>(&values) * terms[i]
                    } else {
                        point::<D>(&values) * terms[i].norm()
                    };
                    loads.nodal_forces.push((i, force));
                }
            }
        }
    }
    Ok(loads)
}

/// The total reaction of each region.
fn reaction_totals<const D: usize>(
    simulation: &Simulation<D>,
    regions: &[(String, Vec<usize>)],
) -> Vec<Point<D>> {
    let reactions = simulation.reactions();
    regions
        .iter()
        .map(|(_, nodes)| nodes.iter().map(|&i| reactions[i]).sum())
        .collect()
}

/// The named regions of velocity conditions (each once), whose reactions are reported.
fn reaction_regions(
    dynamics: &DynamicsSettings,
    flags: &[(String, Vec<u8>)],
) -> Vec<(String, Vec<usize>)> {
    let mut regions: Vec<(String, Vec<usize>)> = Vec::new();
    for c in &dynamics.conditions {
        if let (ConditionKind::Velocity, Some(name)) = (c.kind, &c.region) {
            if !regions.iter().any(|(n, _)| n == name) {
                regions.push((name.clone(), region_nodes(flags, &c.region)));
            }
        }
    }
    regions
}

fn initial_velocities<const D: usize>(
    reference: &[Point<D>],
    field: &InitialVelocity,
) -> Vec<Point<D>> {
    match field {
        InitialVelocity::Rest => vec![Point::<D>::zeros(); reference.len()],
        InitialVelocity::Field(expressions) => reference
            .iter()
            .map(|x| {
                let at = super::statics::coordinates(x);
                Point::<D>::from_iterator(expressions.iter().map(|e: &Expression| e.eval(at)))
            })
            .collect(),
        InitialVelocity::CantileverBending {
            root,
            length,
            tip_velocity,
        } => {
            let shape = cantilever_bending(*length);
            reference
                .iter()
                .map(|x| {
                    let mut v = Point::<D>::zeros();
                    let s = x[0] - root;
                    if s > 0.0 {
                        v[1] = tip_velocity * shape(s) / shape(*length);
                    }
                    v
                })
                .collect()
        }
    }
}

/// Per body `body_<k>_velocity_<axis>` and `body_<k>_centre_<axis>` (mass-weighted), and
/// `body_gap_ratio`: the smallest distance between particles of different bodies over `h`
/// (capped at 10).
fn body_metrics<const D: usize>(
    metrics: &mut Metrics,
    simulation: &Simulation<D>,
    body_of: &[u32],
    count: usize,
    h: f64,
) {
    let masses = simulation.formulation.masses();
    let state = &simulation.state;
    let mut mass = vec![0.0; count];
    let mut momentum = vec![Point::<D>::zeros(); count];
    let mut moment = vec![Point::<D>::zeros(); count];
    for i in 0..simulation.len() {
        let b = body_of[i] as usize;
        mass[b] += masses[i];
        momentum[b] += state.velocities[i] * masses[i];
        moment[b] += state.positions[i] * masses[i];
    }
    for b in 0..count {
        for (c, axis) in ["x", "y", "z"].iter().take(D).enumerate() {
            metrics.insert(
                format!("body_{b}_velocity_{axis}"),
                momentum[b][c] / mass[b],
            );
            metrics.insert(format!("body_{b}_centre_{axis}"), moment[b][c] / mass[b]);
        }
    }
    let cap = 10.0 * h;
    let mut gap = cap;
    if let Ok(list) = nodal_core::neighbours::CellList::new(&state.positions, cap) {
        for (i, x) in state.positions.iter().enumerate() {
            list.for_each_within(x, |j| {
                if body_of[j as usize] != body_of[i] {
                    gap = gap.min((state.positions[j as usize] - x).norm());
                }
            });
        }
    }
    metrics.insert("body_gap_ratio".into(), gap / h);
}

/// `F` embedded in 3D (plane strain: `F_zz = 1`).
fn embed<const D: usize>(f: &Tensor<D>) -> Tensor<3> {
    let mut g = Tensor::<3>::identity();
    for a in 0..D {
        for b in 0..D {
            g[(a, b)] = f[(a, b)];
        }
    }
    g
}

/// The point arrays of a frame: those of every problem (`node_id`, reference `volume`,
/// `neighbour_count` of the reference stencils, `boundary`), then the motion and the stresses.
fn frame_fields<const D: usize>(
    simulation: &Simulation<D>,
    cloud: &PointCloud<D>,
    disc: &Discretisation<D>,
    flags: &[(String, Vec<u8>)],
) -> Vec<Field> {
    let stresses: Vec<Tensor<3>> = simulation
        .deformation()
        .iter()
        .map(|f| {
            let f3 = embed(f);
            let p = simulation.material.energy_and_stress(&f3).1;
            cauchy_stress(&p, &f3)
        })
        .collect();
    let component = |a: usize, b: usize| stresses.iter().map(|s| s[(a, b)]).collect::<Vec<_>>();
    let von_mises = stresses
        .iter()
        .map(|s| {
            let deviator = s - Tensor::<3>::identity() * (s.trace() / 3.0);
            (1.5 * deviator.norm_squared()).sqrt()
        })
        .collect();
    let mut fields = super::node_fields(
        cloud,
        &disc.neighbours,
        simulation.formulation.reference_volumes().to_vec(),
    );
    fields.extend([
        Field::vector("displacement", &simulation.displacements()),
        Field::vector("velocity", &simulation.state.velocities),
        Field::scalar("stress_xx", component(0, 0)),
        Field::scalar("stress_yy", component(1, 1)),
        Field::scalar("stress_zz", component(2, 2)),
        Field::scalar("stress_xy", component(0, 1)),
        Field::scalar("von_mises", von_mises),
        Field::scalar(
            "jacobian",
            simulation
                .deformation()
                .iter()
                .map(nodal_dynamics::tensor::determinant)
                .collect(),
        ),
        Field::vector("dual_one", &disc.dual_one()),
    ]);
    if let Some(current) = simulation.formulation.current_dual_one() {
        fields.push(Field::vector("dual_one_current", &current));
    }
    if D == 3 {
        fields.push(Field::scalar("stress_yz", component(1, 2)));
        fields.push(Field::scalar("stress_xz", component(0, 2)));
    }
    for (name, f) in flags {
        fields.push(Field::flag(&format!("region_{name}"), f.clone()));
    }
    fields
}

/// Writes `checkpoint.json` for the current state.
fn checkpoint<const D: usize>(
    simulation: &Simulation<D>,
    frame: usize,
    series: &Series,
    history: &History,
    probes: &[Probe],
    directory: &Path,
) -> anyhow::Result<()> {
    Checkpoint::new(
        &simulation.state,
        simulation.formulation.state_variables(),
        &simulation.energies,
        simulation.initial_energy,
        frame,
        series.frames(),
        history,
        probes,
    )
    .with_viscous_forces(simulation.viscous_forces())
    .write(directory)
}

/// Adds the current step to the balances and probes, and to the tables when `row`.
fn record<const D: usize>(
    history: &mut History,
    simulation: &Simulation<D>,
    probes: &mut [Probe],
    regions: &[(String, Vec<usize>)],
    row: bool,
) {
    let e = &simulation.energies;
    let t = simulation.state.time;
    history.drift = history
        .drift
        .max((e.total() - simulation.initial_energy).abs());
    history.scale = history
        .scale
        .max(simulation.initial_energy.abs())
        .max(e.kinetic + e.stored + e.dissipated);
    let mut probe_row = row.then(|| Vec::with_capacity(1 + 2 * D * probes.len()));
    if let Some(r) = &mut probe_row {
        r.push(t);
    }
    for probe in probes.iter_mut() {
        let (u, v) = probe.record(simulation);
        if let Some(r) = &mut probe_row {
            r.extend(u.iter().chain(v.iter()));
        }
    }
    if let Some(probe_row) = probe_row {
        history.energy_rows.push(vec![
            simulation.state.step as f64,
            t,
            e.kinetic,
            e.stored,
            e.external_work,
            e.dissipated,
            e.total(),
        ]);
        history.probe_rows.push(probe_row);
        if !regions.is_empty() {
            let totals = reaction_totals(simulation, regions);
            history.reaction_rows.push(
                std::iter::once(t)
                    .chain(totals.iter().flat_map(|r| r.iter().copied()))
                    .collect(),
            );
        }
    }
}

/// `energy.csv`, `probes.csv` (with probes) and `reactions.csv` (with velocity regions:
/// `time, reaction_<region>_<axis>…`).
fn write_tables(
    history: &History,
    directory: &Path,
    probes: &[Probe],
    regions: &[(String, Vec<usize>)],
) -> anyhow::Result<()> {
    let header: Vec<String> = [
        "step",
        "time",
        "kinetic",
        "stored",
        "external_work",
        "dissipated",
        "total",
    ]
    .map(String::from)
    .to_vec();
    write_table(&directory.join("energy.csv"), &header, &history.energy_rows)?;
    if !probes.is_empty() {
        let dimension = (history.probe_rows[0].len() - 1) / (2 * probes.len());
        let mut header = vec!["time".to_string()];
        for p in probes {
            for q in ["u", "v"] {
                for axis in ["x", "y", "z"].iter().take(dimension) {
                    header.push(format!("{}_{q}{axis}", p.name));
                }
            }
        }
        write_table(&directory.join("probes.csv"), &header, &history.probe_rows)?;
    }
    if !regions.is_empty() && !history.reaction_rows.is_empty() {
        let dimension = (history.reaction_rows[0].len() - 1) / regions.len();
        let mut header = vec!["time".to_string()];
        for (name, _) in regions {
            for axis in ["x", "y", "z"].iter().take(dimension) {
                header.push(format!("reaction_{name}_{axis}"));
            }
        }
        write_table(
            &directory.join("reactions.csv"),
            &header,
            &history.reaction_rows,
        )?;
    }
    Ok(())
}

/// The energy and probe metrics.
fn metrics<const D: usize>(
    history: &History,
    simulation: &Simulation<D>,
    probes: &[Probe],
) -> Metrics {
    let mut metrics = Metrics::new();
    let e = &simulation.energies;
    metrics.insert("energy_initial".into(), simulation.initial_energy);
    metrics.insert("energy_kinetic".into(), e.kinetic);
    metrics.insert("energy_stored".into(), e.stored);
    metrics.insert("external_work".into(), e.external_work);
    metrics.insert("energy_dissipated".into(), e.dissipated);
    metrics.insert(
        "energy_drift_rel".into(),
        if history.scale > 0.0 {
            history.drift / history.scale
        } else {
            0.0
        },
    );
    for probe in probes {
        let name = &probe.name;
        if let Some(p) = probe.crossings.period() {
            metrics.insert(format!("probe_{name}_period"), p);
        }
        metrics.insert(format!("probe_{name}_max"), probe.max);
        metrics.insert(format!("probe_{name}_min"), probe.min);
        for (c, axis) in ["x", "y", "z"].iter().take(D).enumerate() {
            metrics.insert(
                format!("probe_{name}_position_{axis}"),
                simulation.formulation.reference()[probe.particle][c],
            );
        }
    }
    metrics
}
