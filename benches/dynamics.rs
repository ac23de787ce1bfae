//! Explicit dynamics: one velocity-Verlet step (forces, kicks, drift, energy balance, checks) of
//! the oscillating plate (`cases/oscillating_plate.toml`: total Lagrangian, neo-Hookean,
//! corrected RSPH1, Wendland C2 `H = 2.6 h`) at the case's resolution (dx = 0.002, 1300
//! particles) and at dx = 0.0002 (1.3e5 particles), on 1 and 2 threads. Criterion reports
//! particle-steps per second as "elements/s". Goals (issue 5): ≥ 1.9e6 single-threaded on the
//! case (10× PySPH 1.0b2, 1.8e5 on this machine), and 2 threads ≥ 1.8× one thread at 1e5.
//! The same plate in the updated-Lagrangian formulation (group `dynamics_step_updated`: RSPH1
//! rebuilt on the current positions every step, hourglass control `c_hg = 1`, the uniform
//! pressure's vectors) measures what the current-configuration operators cost. Group
//! `dynamics_step_plastic`: the total-Lagrangian plate of J2 plasticity on the Hencky law with a
//! yield stress of 100 Pa, so that every particle returns at every step (the return map's
//! eigen-decomposition and logarithms, its worst case), against `dynamics_step`.
//! Group `dynamics_step_mls2`: the total-Lagrangian plate with corrected MLS2 (the thin-body
//! option, `operators.gradient = "mls2"`), against `dynamics_step`: the same pairs, so the same
//! step; only the set-up differs.
//! Group `dynamics_step_3d`: the twisting column (`cases/twisting_column_3d.toml`, total
//! Lagrangian, neo-Hookean, RSPH1 with the approximate correction to `‖∇̃*1‖_L2 ≤ 1`, about 72
//! neighbours per particle) at h = 0.1 (6 300 particles) and 0.05 (50 400).
//! Run with `cargo bench --bench dynamics`.

use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{
    criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion, Throughput,
};
use nodal::core::discretise::CorrectionChoice;
use nodal::core::operator::GradientKind;
use nodal::dynamics::reference::{OscillatingPlate, TwistingColumn};
use nodal::dynamics::{FormulationChoice, Hardening, Simulation, J2};

/// What a group measures.
#[derive(Clone, Copy, PartialEq)]
enum Variant {
    Total,
    Updated,
    Plastic,
    Quadratic,
}

/// The oscillating plate at spacing `h`, released with `V_f = 0.05`, after 50 steps, in the
/// total-Lagrangian formulation, the updated-Lagrangian one with `c_hg = 1`, the total one
/// with a plastic material that yields everywhere, or the total one with corrected MLS2.
fn plate(h: f64, variant: Variant) -> Simulation<2> {
    let plate = OscillatingPlate {
        spacing: h,
        gradient: if variant == Variant::Quadratic {
            GradientKind::Mls2
        } else {
            GradientKind::Rsph1
        },
        ..OscillatingPlate::default()
    };
    let (cloud, disc, kernel) = plate.discretise().unwrap();
    let mut problem = plate.problem(&cloud, 1.0);
    if variant == Variant::Plastic {
        problem.material = plate.material().with_plasticity(J2 {
            yield_stress: 100.0,
            hardening: Hardening::Linear { modulus: 1e5 },
        });
    }
    if variant == Variant::Updated {
        problem.formulation = FormulationChoice::UpdatedLagrangian {
            gradient: GradientKind::Rsph1,
            skin: 0.2,
            uniform_pressure: 0.0,
            artificial_stress: None,
        };
        problem.hourglass = 1.0;
    }
    problem.probes.clear();
    let mut run = problem.start(&cloud, disc, &kernel).unwrap();
    for _ in 0..50 {
        run.simulation.step().unwrap();
    }
    run.simulation
}

/// The twisting column at spacing `h` after 20 steps.
fn column(h: f64) -> Simulation<3> {
    let column = TwistingColumn {
        spacing: h,
        correction: CorrectionChoice::Approximate { tolerance: 1.0 },
        ..TwistingColumn::default()
    };
    let (cloud, disc, kernel) = column.discretise().unwrap();
    let problem = column.problem(&cloud, 1.0);
    let mut run = problem.start(&cloud, disc, &kernel).unwrap();
    for _ in 0..20 {
        run.simulation.step().unwrap();
    }
    run.simulation
}

fn bench_step(c: &mut Criterion) {
    for (name, variant) in [
        ("dynamics_step", Variant::Total),
        ("dynamics_step_updated", Variant::Updated),
        ("dynamics_step_plastic", Variant::Plastic),
        ("dynamics_step_mls2", Variant::Quadratic),
    ] {
        bench_formulation(c, name, variant);
    }
    let mut group = c.benchmark_group("dynamics_step_3d");
    configure(&mut group);
    for h in [0.1, 0.05] {
        let simulation = column(h);
        measure(&mut group, simulation);
    }
    group.finish();
}

fn configure(group: &mut BenchmarkGroup<'_, WallTime>) {
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(8));
}

/// One step of `simulation` on 1 and 2 threads, in particle-steps per second.
fn measure<const D: usize>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    mut simulation: Simulation<D>,
) {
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

fn bench_formulation(c: &mut Criterion, name: &str, variant: Variant) {
    let mut group = c.benchmark_group(name);
    configure(&mut group);
    for h in [0.002, 0.0002] {
        measure(&mut group, plate(h, variant));
    }
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
