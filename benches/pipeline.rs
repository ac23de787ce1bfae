//! The whole static pipeline of the 2D Poisson benchmark (`cases/bench/poisson_2d.toml`): cloud
//! generation (fitted, ±25 % jittered unit square) → `discretise` (neighbours, Wendland C2
//! `H = 2.6 h`, Voronoi volumes, RSPH1, exact correction) → `nodal_elliptic::solve` of
//! `Diffusion` (2-ring pattern, assembly, sparse Cholesky) for `u = sin(πx)eʸ + xy`, Dirichlet on x = 0, Neumann elsewhere,
//! at about 1e4 and 1e5 nodes. Run with `cargo bench --bench pipeline` (~5 min: one 1e5
//! iteration takes about 10 s on 2 cores). The relative L2 error of one run per size is printed
//! first, so that a faster pipeline that became less accurate shows.

use std::f64::consts::PI;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal::core::discretise::{discretise, DiscretisationSpec};
use nodal::core::geometry::Cuboid;
use nodal::core::kernel::{Kernel, KernelKind};
use nodal::core::Point;
use nodal::elliptic::norms::relative_l2;
use nodal::elliptic::{
    solve, BoundarySamples, Diffusion, DirichletMethod, Discretisation, LinearSolver,
    ScalarCondition,
};

fn exact(x: &Point<2>) -> f64 {
    (PI * x[0]).sin() * x[1].exp() + x[0] * x[1]
}

fn exact_gradient(x: &Point<2>) -> Point<2> {
    Point::<2>::new(
        PI * (PI * x[0]).cos() * x[1].exp() + x[1],
        (PI * x[0]).sin() * x[1].exp() + x[0],
    )
}

/// One run of the pipeline at spacing `h`: the solution's relative L2 error.
fn pipeline(h: f64) -> f64 {
    let domain = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap();
    let lattice = CloudSpec::uniform(
        h,
        Layout::Jittered {
            jitter: 0.25,
            seed: 1,
        },
        BoundaryMode::Fitted,
    );
    let cloud = generate(&domain, &lattice).unwrap();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
    let spec = DiscretisationSpec::default();
    let d = discretise(&cloud, Some(&lattice), &kernel, &domain, &spec).unwrap();
    let samples = BoundarySamples::from_core(&cloud, &d, &kernel, &domain, &spec).unwrap();
    let conditions: Vec<ScalarCondition> = samples
        .position
        .iter()
        .zip(&samples.normal)
        .map(|(x, n)| {
            if x[0] <= 1e-6 * h {
                ScalarCondition::Dirichlet(exact(x))
            } else {
                ScalarCondition::Neumann(exact_gradient(x).dot(n))
            }
        })
        .collect();
    let source: Vec<f64> = cloud
        .points
        .iter()
        .map(|x| (PI * PI - 1.0) * (PI * x[0]).sin() * x[1].exp())
        .collect();
    let disc = Discretisation::from_core(&cloud, &d, &samples);
    let problem = Diffusion {
        conductivity: 1.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let solution = solve(&problem, &disc, LinearSolver::Cholesky).unwrap();
    let u_exact: Vec<f64> = cloud.points.iter().map(exact).collect();
    relative_l2(&d.volumes, &solution.u, &u_exact)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("pipeline_poisson_2d");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(20));
    for (nodes, h) in [(10_201_u64, 0.01), (100_489, 0.00316)] {
        eprintln!(
            "pipeline_poisson_2d/{nodes}: relative L2 error {:.3e}",
            pipeline(h)
        );
        group.throughput(Throughput::Elements(nodes));
        group.bench_with_input(BenchmarkId::new("total", nodes), &h, |b, &h| {
            b.iter(|| pipeline(h))
        });
    }
    group.finish();
}

// No plots: criterion's plotters backend panics here for want of a system font (FontUnavailable).
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
