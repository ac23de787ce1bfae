//! Assembly and solve of the 2D Poisson problem on fitted, ±25 % jittered unit squares
//! (Wendland C2, H = 2.6 h, Voronoi volumes, MLS; uncorrected, which has the same sparsity as
//! the corrected operator), at about 1e4 and 1e5 nodes. Run with `cargo bench --bench elliptic`;
//! the whole pipeline is `benches/pipeline.rs`, its figures are in docs/performance.md.

use std::f64::consts::PI;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal::core::discretise::{discretise, BoundaryChoice, CorrectionChoice, DiscretisationSpec};
use nodal::core::geometry::Cuboid;
use nodal::core::kernel::{Kernel, KernelKind};
use nodal::core::operator::GradientKind;
use nodal::core::Point;
use nodal::elliptic::{
    solve_system, BoundarySamples, Diffusion, DirichletMethod, Discretisation, LinearSolver,
    Pattern, ScalarCondition,
};

/// The operators of one cloud.
struct Setup {
    cloud: PointCloud<2>,
    operators: nodal::core::discretise::Discretisation<2>,
    boundary: BoundarySamples<2>,
    conditions: Vec<ScalarCondition>,
    source: Vec<f64>,
}

impl Setup {
    fn new(nodes: f64) -> Self {
        let h = 1.0 / nodes.sqrt();
        let domain = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap();
        let spec = CloudSpec::uniform(
            h,
            Layout::Jittered {
                jitter: 0.25,
                seed: 1,
            },
            BoundaryMode::Fitted,
        );
        let cloud = generate(&domain, &spec).unwrap();
        let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
        let operators = DiscretisationSpec {
            gradient: GradientKind::Mls,
            correction: CorrectionChoice::None,
            boundary: BoundaryChoice::Nodes,
            ..DiscretisationSpec::default()
        };
        let d = discretise(&cloud, Some(&spec), &kernel, &domain, &operators).unwrap();
        let boundary =
            BoundarySamples::from_core(&cloud, &d, &kernel, &domain, &operators).unwrap();
        let conditions = boundary
            .position
            .iter()
            .map(|x| {
                if x[0] < 1e-9 {
                    ScalarCondition::Dirichlet(0.0)
                } else {
                    ScalarCondition::Neumann(1.0)
                }
            })
            .collect();
        let source = cloud.points.iter().map(|x| (PI * x[0]).sin()).collect();
        Self {
            cloud,
            operators: d,
            boundary,
            conditions,
            source,
        }
    }

    fn disc(&self) -> Discretisation<'_, 2> {
        Discretisation::from_core(&self.cloud, &self.operators, &self.boundary)
    }

    fn problem(&self) -> Diffusion<'_> {
        Diffusion {
            conductivity: 1.0,
            source: &self.source,
            conditions: &self.conditions,
            dirichlet: DirichletMethod::Strong,
        }
    }
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("poisson_2d");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(10));
    for nodes in [1e4, 1e5] {
        let setup = Setup::new(nodes);
        let n = setup.cloud.len();
        group.throughput(Throughput::Elements(n as u64));
        let disc = setup.disc();
        let problem = setup.problem();
        group.bench_with_input(BenchmarkId::new("pattern", n), &n, |b, _| {
            b.iter(|| Pattern::two_ring(disc.neighbours))
        });
        let pattern = Pattern::two_ring(disc.neighbours);
        group.bench_with_input(BenchmarkId::new("assembly", n), &n, |b, _| {
            b.iter(|| problem.assemble(&disc, &pattern).unwrap())
        });
        let system = problem.assemble(&disc, &pattern).unwrap();
        group.bench_with_input(BenchmarkId::new("cholesky", n), &n, |b, _| {
            b.iter(|| solve_system(&system, LinearSolver::Cholesky).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
