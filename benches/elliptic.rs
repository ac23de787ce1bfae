//! Assembly and solve of the 2D Poisson problem on fitted, ±25 % jittered unit squares
//! (Wendland C2, H = 2.6 h, Voronoi volumes, MLS; uncorrected, which has the same sparsity as
//! the corrected operator), at about 1e4 and 1e5 nodes. Run with `cargo bench --bench elliptic`;
//! the whole pipeline is `benches/pipeline.rs`, its figures are in docs/performance.md.

use std::f64::consts::PI;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal::core::discretise::{
    discretise, BoundaryChoice, BoundaryModel, CorrectionChoice, DiscretisationSpec, VolumeChoice,
};
use nodal::core::geometry::Cuboid;
use nodal::core::kernel::{Kernel, KernelKind};
use nodal::core::neighbours::{Neighbours, SearchMethod};
use nodal::core::operator::{Gradient, GradientKind};
use nodal::core::Point;
use nodal::elliptic::{
    solve_system, BoundarySamples, Diffusion, DirichletMethod, Discretisation, LinearSolver,
    Pattern, ScalarCondition,
};

/// The operators of one cloud.
struct Setup {
    points: Vec<Point<2>>,
    neighbours: Neighbours,
    volumes: Vec<f64>,
    gradient: Gradient<2>,
    boundary: BoundarySamples<2>,
    spacing: f64,
    conditions: Vec<ScalarCondition>,
    source: Vec<f64>,
}

impl Setup {
    fn new(nodes: f64) -> Self {
        let h = 1.0 / nodes.sqrt();
        let domain = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap();
        let spec = CloudSpec {
            spacing: h,
            layout: Layout::Jittered {
                jitter: 0.25,
                seed: 1,
            },
            boundary: BoundaryMode::Fitted,
            grading: None,
        };
        let cloud = generate(&domain, &spec).unwrap();
        let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
        let operators = DiscretisationSpec {
            gradient: GradientKind::Mls,
            volumes: VolumeChoice::Voronoi,
            correction: CorrectionChoice::None,
            boundary: BoundaryChoice::Nodes,
            voronoi_samples: 4,
            search: SearchMethod::CellList,
            cracks: Vec::new(),
        };
        let d = discretise(&cloud, Some(&spec), &kernel, &domain, &operators).unwrap();
        let BoundaryModel::Nodes(terms) = &d.boundary else {
            unreachable!("a fitted cloud carries its boundary terms at nodes")
        };
        let boundary = BoundarySamples::at_nodes(&cloud.points, &terms.terms);
        let points = cloud.points;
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
        let source = points.iter().map(|x| (PI * x[0]).sin()).collect();
        Self {
            points,
            neighbours: d.neighbours,
            volumes: d.volumes,
            gradient: d.gradient,
            boundary,
            spacing: h,
            conditions,
            source,
        }
    }

    fn disc(&self) -> Discretisation<'_, 2> {
        Discretisation {
            points: &self.points,
            neighbours: &self.neighbours,
            volumes: &self.volumes,
            gradient: &self.gradient,
            boundary: &self.boundary,
            spacing: self.spacing,
            node_spacing: None,
        }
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
        let n = setup.points.len();
        group.throughput(Throughput::Elements(n as u64));
        let disc = setup.disc();
        let problem = setup.problem();
        group.bench_with_input(BenchmarkId::new("pattern", n), &n, |b, _| {
            b.iter(|| Pattern::two_ring(&setup.neighbours))
        });
        let pattern = Pattern::two_ring(&setup.neighbours);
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
