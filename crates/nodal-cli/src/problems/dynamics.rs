//! Problem `"dynamics"`: a total-Lagrangian body built from the cloud's operators in the
//! reference configuration, advanced to `dynamics.end_time`, with frames at regular times,
//! `energy.csv`, `probes.csv` and the metrics of `summary.json`.

use std::path::Path;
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
    cantilever_bending, cauchy_stress, period, Body, Loads, PrescribedVelocity, Probe,
    Settings as Numerics, Simulation, Tensor,
};

use super::Evaluation;
use crate::case::schema::{ConditionKind, ProbeQuantity};
use crate::case::settings_dynamics::{DynamicsSettings, InitialVelocity};
use crate::case::Settings;
use crate::io::series::Series;
use crate::io::summary::Metrics;
use crate::io::table::write_table;
use crate::io::vtk::{coordinates, write_frame, Field};
use crate::progress::Progress;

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
}

/// Runs the case from `input`, writing into `directory` (created here).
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
    } = *input;
    let start = Instant::now();
    let dynamics = settings.dynamics.as_ref().expect("checked by Settings");
    let mut operators = settings.operators.spec(settings.search);
    operators.boundary = BoundaryChoice::Nodes;
    let disc = discretise(cloud, spec, kernel, domain, &operators)?;
    let mut timings: Vec<(String, f64)> = disc
        .timings
        .iter()
        .map(|(s, t)| (s.to_string(), *t))
        .collect();
    let body = Body::from_discretisation(cloud.points.clone(), &disc, dynamics.material.density);
    let loads = loads(&body, &disc, dynamics, flags, cloud.spacing)?;
    let velocities = initial_velocities(&body.reference, &dynamics.initial_velocity);
    let numerics = Numerics {
        spacing: cloud.spacing,
        cfl: dynamics.cfl,
        time_step: dynamics.time_step,
        hourglass: dynamics.hourglass,
        damping: dynamics.damping,
        energy_limit: dynamics.energy_limit,
        bounds: dynamics.bounds.as_ref().map(|(a, b)| (point(a), point(b))),
    };
    let mut simulation = Simulation::new(body, dynamics.material, &loads, numerics, velocities);
    let mut probes: Vec<Probe<D>> = dynamics
        .probes
        .iter()
        .map(|p| Probe::nearest(&p.name, &point(&p.position), &simulation.body.reference))
        .collect();
    timings.push(("setup".into(), start.elapsed().as_secs_f64()));

    std::fs::create_dir_all(directory)
        .with_context(|| format!("cannot create {}", directory.display()))?;
    let mut series = Series::new(directory, &settings.name);
    let end_time = dynamics.end_time;
    let stride = ((end_time / simulation.time_step()) / TABLE_ROWS)
        .ceil()
        .max(1.0) as u64;
    let mut history = History::new();
    let mut frame = 0usize;
    let mut output_seconds = 0.0;
    let mut write = |simulation: &Simulation<D>, frame: usize, series: &mut Series| {
        let clock = Instant::now();
        let file = format!("{}_{frame:04}.vtp", settings.name);
        write_frame(
            &directory.join(&file),
            &settings.name,
            coordinates(&simulation.state.positions),
            frame_fields(simulation, &disc, flags),
        )?;
        series
            .push(simulation.state.time, &file)
            .with_context(|| format!("cannot write {}", series.path().display()))?;
        output_seconds += clock.elapsed().as_secs_f64();
        anyhow::Ok(())
    };
    write(&simulation, frame, &mut series)?;
    history.record(&simulation, &mut probes, true);
    let stepping = Instant::now();
    let mut ticks = 0;
    let mut failure = None;
    while simulation.state.time < end_time * (1.0 - 1e-12) {
        if let Err(e) = simulation.step() {
            failure = Some(e);
            break;
        }
        let due = (simulation.state.time / end_time * dynamics.frames as f64 + 1e-9).floor();
        let row = simulation.state.step % stride == 0;
        history.record(&simulation, &mut probes, row);
        if due as usize > frame {
            frame = due as usize;
            write(&simulation, frame, &mut series)?;
        }
        let tick = ((simulation.state.time / end_time) * PROGRESS_TICKS as f64) as u64;
        while ticks < tick.min(PROGRESS_TICKS) {
            progress.advance();
            ticks += 1;
        }
    }
    let stepping_seconds = stepping.elapsed().as_secs_f64() - output_seconds;
    history.write(directory, &probes)?;
    if let Some(e) = failure {
        return Err(anyhow::anyhow!(
            "the run stopped: {e}. The last good frame is frame {frame} in {}; energy.csv and probes.csv hold the history up to the failure",
            series.path().display()
        ));
    }
    let mut metrics = history.metrics(&simulation, &probes, dynamics);
    let steps = simulation.state.step as f64;
    metrics.insert("steps".into(), steps);
    metrics.insert("end_time".into(), simulation.state.time);
    metrics.insert("time_step_mean".into(), simulation.state.time / steps);
    metrics.insert("wave_speed".into(), simulation.wave_speed());
    metrics.insert(
        "particle_steps_per_second".into(),
        simulation.body.len() as f64 * steps / stepping_seconds,
    );
    metrics.insert(
        "min_spacing_ratio".into(),
        min_pair_distance(&simulation) / cloud.spacing,
    );
    metrics.insert("compat_error_l2".into(), disc.compatibility.l2);
    metrics.insert("nodes".into(), cloud.len() as f64);
    metrics.insert(
        "neighbours_mean".into(),
        disc.neighbours.pair_count() as f64 / cloud.len() as f64,
    );
    for (name, nodes) in reaction_regions(flags, &loads) {
        let reactions = simulation.reactions();
        let total: Point<D> = nodes.iter().map(|&i| reactions[i]).sum();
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

/// Gravity, tractions `t s_k` on the nodes of a region that carry boundary measure `s_k`, and
/// prescribed velocities on the nodes of a region.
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
                let mut velocity = [None; D];
                for (slot, v) in velocity.iter_mut().zip(&c.values) {
                    *slot = *v;
                }
                loads
                    .prescribed
                    .push(PrescribedVelocity { nodes, velocity });
            }
            _ => {
                let traction = Point::<D>::from_iterator(c.values.iter().map(|v| v.unwrap_or(0.0)));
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
                    loads.nodal_forces.push((i, traction * terms[i].norm()));
                }
            }
        }
    }
    Ok(loads)
}

/// Regions of velocity conditions, whose reactions are reported.
fn reaction_regions<const D: usize>(
    flags: &[(String, Vec<u8>)],
    loads: &Loads<D>,
) -> Vec<(String, Vec<usize>)> {
    flags
        .iter()
        .filter_map(|(name, _)| {
            let nodes = region_nodes(flags, &Some(name.clone()));
            loads
                .prescribed
                .iter()
                .any(|p| p.nodes == nodes)
                .then(|| (name.clone(), nodes))
        })
        .collect()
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

/// The smallest distance between two stencil neighbours.
fn min_pair_distance<const D: usize>(simulation: &Simulation<D>) -> f64 {
    let x = &simulation.state.positions;
    (0..simulation.body.len())
        .flat_map(|i| {
            simulation
                .body
                .row(i)
                .iter()
                .map(move |p| (x[p.j as usize] - x[i]).norm())
        })
        .fold(f64::INFINITY, f64::min)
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

fn frame_fields<const D: usize>(
    simulation: &Simulation<D>,
    disc: &Discretisation<D>,
    flags: &[(String, Vec<u8>)],
) -> Vec<Field> {
    let n = simulation.body.len();
    let stresses: Vec<Tensor<3>> = simulation
        .forces
        .deformation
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
    let mut fields = vec![
        Field::count("node_id", (0..n as u32).collect()),
        Field::scalar("volume", simulation.body.volumes.clone()),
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
                .forces
                .deformation
                .iter()
                .map(nodal_dynamics::tensor::determinant)
                .collect(),
        ),
        Field::vector("dual_one", &disc.dual_one()),
    ];
    if D == 3 {
        fields.push(Field::scalar("stress_yz", component(1, 2)));
        fields.push(Field::scalar("stress_xz", component(0, 2)));
    }
    for (name, f) in flags {
        fields.push(Field::flag(&format!("region_{name}"), f.clone()));
    }
    fields
}

/// Energy rows, the drift of the balance, and the probes' scalar signals.
struct History {
    energy_rows: Vec<Vec<f64>>,
    probe_rows: Vec<Vec<f64>>,
    drift: f64,
    scale: f64,
    times: Vec<f64>,
}

impl History {
    fn new() -> Self {
        Self {
            energy_rows: Vec::new(),
            probe_rows: Vec::new(),
            drift: 0.0,
            scale: 0.0,
            times: Vec::new(),
        }
    }

    fn record<const D: usize>(
        &mut self,
        simulation: &Simulation<D>,
        probes: &mut [Probe<D>],
        row: bool,
    ) {
        let e = &simulation.energies;
        let t = simulation.state.time;
        self.drift = self
            .drift
            .max((e.total() - simulation.initial_energy).abs());
        self.scale = self
            .scale
            .max(simulation.initial_energy.abs())
            .max(e.kinetic + e.stored + e.dissipated);
        self.times.push(t);
        let mut probe_row = vec![t];
        for probe in probes.iter_mut() {
            let i = probe.particle;
            let u = simulation.state.positions[i] - simulation.body.reference[i];
            let v = simulation.state.velocities[i];
            probe.record(t, u, v);
            probe_row.extend(u.iter().chain(v.iter()));
        }
        if row {
            self.energy_rows.push(vec![
                simulation.state.step as f64,
                t,
                e.kinetic,
                e.stored,
                e.external_work,
                e.dissipated,
                e.total(),
            ]);
            self.probe_rows.push(probe_row);
        }
    }

    fn write<const D: usize>(&self, directory: &Path, probes: &[Probe<D>]) -> anyhow::Result<()> {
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
        write_table(&directory.join("energy.csv"), &header, &self.energy_rows)?;
        if !probes.is_empty() {
            let axes = ["x", "y", "z"];
            let mut header = vec!["time".to_string()];
            for p in probes {
                for q in ["u", "v"] {
                    for axis in axes.iter().take(D) {
                        header.push(format!("{}_{q}{axis}", p.name));
                    }
                }
            }
            write_table(&directory.join("probes.csv"), &header, &self.probe_rows)?;
        }
        Ok(())
    }

    fn metrics<const D: usize>(
        &self,
        simulation: &Simulation<D>,
        probes: &[Probe<D>],
        dynamics: &DynamicsSettings,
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
            if self.scale > 0.0 {
                self.drift / self.scale
            } else {
                0.0
            },
        );
        for (probe, settings) in probes.iter().zip(&dynamics.probes) {
            let signal: Vec<f64> = probe
                .samples
                .iter()
                .map(|s| match settings.quantity {
                    ProbeQuantity::Displacement => s.displacement[settings.component],
                    ProbeQuantity::Velocity => s.velocity[settings.component],
                })
                .collect();
            let name = &probe.name;
            if let Some(p) = period(&self.times, &signal) {
                metrics.insert(format!("probe_{name}_period"), p);
            }
            let max = signal.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min = signal.iter().copied().fold(f64::INFINITY, f64::min);
            metrics.insert(format!("probe_{name}_max"), max);
            metrics.insert(format!("probe_{name}_min"), min);
            for (c, axis) in ["x", "y", "z"].iter().take(D).enumerate() {
                let p = probe.particle;
                metrics.insert(
                    format!("probe_{name}_position_{axis}"),
                    simulation.body.reference[p][c],
                );
            }
        }
        metrics
    }
}
