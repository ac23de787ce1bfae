//! Explicit dynamics: one velocity-Verlet step (forces, kicks, drift, energy balance, checks) of
//! the oscillating plate (`cases/oscillating_plate.toml`: total Lagrangian, neo-Hookean,
//! corrected RSPH1, Wendland C2 `H = 2.6 h`) at the case's resolution (dx = 0.002, 1300
//! particles) and at dx = 0.0002 (1.3e5 particles), on 1 and 2 threads. Criterion reports
//! particle-steps per second as "elements/s". Goals (issue 5): ≥ 1.9e6 single-threaded on the
//! case (10× PySPH 1.0b2, 1.8e5 on this machine), and 2 threads ≥ 1.8× one thread at 1e5.
//! The same plate in the updated-Lagrangian formulation (group `dynamics_step_updated`: RSPH1
//! rebuilt on the current positions every step, hourglass control `c_hg = 1`, the uniform
//! pressure's vectors) measures what the current-configuration operators cost.
//! Run with `cargo bench --bench dynamics`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal::core::discretise::{
    discretise, BoundaryChoice, CorrectionChoice, DiscretisationSpec, VolumeChoice,
};
use nodal::core::geometry::Cuboid;
use nodal::core::kernel::{Kernel, KernelKind};
use nodal::core::neighbours::SearchMethod;
use nodal::core::operator::GradientKind;
use nodal::core::Point;
use nodal::dynamics::{
    cantilever_bending, Body, Formulation, Loads, Material, MaterialModel, PrescribedVelocity,
    Settings, Simulation, TimeFunction, TotalLagrangian, UpdatedLagrangian, UpdatedOptions,
};

/// The oscillating plate at spacing `h`, released with `V_f = 0.05`, after 50 steps, in the
/// total-Lagrangian formulation or (`updated`) the updated-Lagrangian one.
fn plate(h: f64, updated: bool) -> Simulation<2> {
    let domain = Cuboid::new(Point::<2>::new(-0.06, -0.01), Point::<2>::new(0.2, 0.01)).unwrap();
    let spec = CloudSpec::uniform(h, Layout::Lattice, BoundaryMode::Embedded);
    let cloud = generate(&domain, &spec).unwrap();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
    let operators = DiscretisationSpec {
        gradient: GradientKind::Rsph1,
        volumes: VolumeChoice::Voronoi,
        correction: CorrectionChoice::Exact,
        boundary: BoundaryChoice::Nodes,
        voronoi_samples: 4,
        search: SearchMethod::CellList,
        cracks: Vec::new(),
    };
    let disc = discretise(&cloud, Some(&spec), &kernel, &domain, &operators).unwrap();
    let material = Material::from_young_poisson(MaterialModel::NeoHookean, 2e6, 0.3975, 1000.0);
    let body = Body::from_discretisation(cloud.points, &disc, material.density);
    let c0 = (material.bulk_modulus() / material.density).sqrt();
    let mode = cantilever_bending(0.2);
    let velocities = body
        .reference
        .iter()
        .map(|x| {
            let vy = if x[0] > 0.0 {
                0.05 * c0 * mode(x[0]) / mode(0.2)
            } else {
                0.0
            };
            Point::<2>::new(0.0, vy)
        })
        .collect();
    let clamp = (0..body.len())
        .filter(|&i| body.reference[i][0] < 0.0)
        .collect();
    let loads = Loads {
        prescribed: vec![PrescribedVelocity {
            nodes: clamp,
            velocity: [
                Some(TimeFunction::Constant(0.0)),
                Some(TimeFunction::Constant(0.0)),
            ],
        }],
        ..Loads::default()
    };
    let settings = Settings {
        spacing: h,
        cfl: 0.4,
        time_step: None,
        damping: 0.0,
        energy_limit: 100.0,
        bounds: None,
    };
    let formulation: Box<dyn Formulation<2>> = if updated {
        Box::new(UpdatedLagrangian::new(
            body.reference,
            body.volumes,
            material,
            kernel,
            UpdatedOptions {
                gradient: GradientKind::Rsph1,
                skin: 0.2,
                uniform_pressure: 0.0,
                artificial_stress: None,
                hourglass: material.mu,
                spacing: h,
            },
        ))
    } else {
        Box::new(TotalLagrangian::new(body, material, 0.05))
    };
    let mut simulation = Simulation::new(formulation, material, None, &loads, settings, velocities);
    for _ in 0..50 {
        simulation.step().unwrap();
    }
    simulation
}

fn bench_step(c: &mut Criterion) {
    for (name, updated) in [("dynamics_step", false), ("dynamics_step_updated", true)] {
        bench_formulation(c, name, updated);
    }
}

fn bench_formulation(c: &mut Criterion, name: &str, updated: bool) {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(8));
    for h in [0.002, 0.0002] {
        let mut simulation = plate(h, updated);
        let n = simulation.len();
        group.throughput(Throughput::Elements(n as u64));
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            group.bench_with_input(
                BenchmarkId::new(format!("{n}_particles"), format!("{threads}_threads")),
                &threads,
                |b, _| b.iter(|| pool.install(|| simulation.step().unwrap())),
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
