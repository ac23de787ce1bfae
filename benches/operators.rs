//! Operator construction and the exact and approximate compatibility corrections on fitted,
//! ±25 % jittered unit squares / cubes (Wendland C2, H = 2.6 h, Voronoi volumes, RSPH1), at about
//! 1e4 and 1e5 nodes in 2D and 1e4 in 3D; and both corrections with boundary points (matrix
//! volumes, the coupled system) on embedded disks / balls cut out of ±20 % jittered lattices
//! (MLS). Run with `cargo bench --bench operators`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal::core::correction::{correct_approximate, correct_exact, CorrectionInput, Solver};
use nodal::core::discretise::{
    discretise, BoundaryModel, CorrectionChoice, Discretisation, DiscretisationSpec,
};
use nodal::core::geometry::{Ball, Cuboid, Sdf};
use nodal::core::kernel::{Kernel, KernelKind, PairKernels};
use nodal::core::neighbours::{cloud_stencils, find_neighbours, Bodies, Neighbours, SearchMethod};
use nodal::core::operator::{
    build_gradient, compatibility_vectors, reverse_pairs, Gradient, GradientKind,
};
use nodal::core::volume::{node_boundary_terms, Dim, VoronoiCellsIn};
use nodal::core::Point;

/// Everything the correction reads.
struct Operators<const D: usize> {
    cloud: PointCloud<D>,
    neighbours: Neighbours,
    kernels: PairKernels<D>,
    volumes: Vec<f64>,
    gradient: Gradient<D>,
    c: Vec<Point<D>>,
}

impl<const D: usize> Operators<D> {
    fn input(&self) -> CorrectionInput<'_, D> {
        let (points, w) = (&self.cloud.points, &self.kernels.value);
        CorrectionInput::new(
            points,
            &self.neighbours,
            w,
            &self.volumes,
            &self.gradient,
            &self.c,
        )
    }
}

/// Neighbours, kernels, Voronoi volumes, boundary terms, RSPH1 and its compatibility vectors.
fn build<const D: usize>(cloud: PointCloud<D>, domain: &dyn Sdf<D>) -> Operators<D>
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let h = cloud.spacing;
    let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
    let neighbours = cloud_stencils(&cloud, kernel.support(), SearchMethod::CellList).unwrap();
    let kernels = PairKernels::new(&cloud.points, &neighbours, &kernel);
    let wide = find_neighbours(&cloud.points, 3.2 * h, SearchMethod::CellList, true).unwrap();
    let cells = Dim::<D>::voronoi_cells(&cloud.points, &wide, domain, 4, &[], None).unwrap();
    let bodies = Bodies::new(&neighbours);
    let boundary =
        node_boundary_terms(&cloud.points, &cells.boundary, &[], &bodies, &cells.volumes).unwrap();
    let volumes = cells.volumes;
    let gradient = build_gradient(
        GradientKind::Rsph1,
        &cloud.points,
        &neighbours,
        &kernels,
        &volumes,
    )
    .unwrap();
    let reverse = reverse_pairs(&neighbours);
    let c = compatibility_vectors(&gradient, &neighbours, &reverse, &volumes, &boundary.terms);
    Operators {
        cloud,
        neighbours,
        kernels,
        volumes,
        gradient,
        c,
    }
}

/// Benches the build at every size, the exact correction up to `exact_up_to` nodes, and the
/// approximate correction (target `‖∇̃*1‖_L2 ≤ 1`) at every size.
fn bench_dimension<const D: usize>(c: &mut Criterion, nodes: &[f64], exact_up_to: f64)
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let domain = Cuboid::new(Point::<D>::zeros(), Point::<D>::repeat(1.0)).unwrap();
    let mut group = c.benchmark_group(format!("operators_{D}d"));
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    for &n in nodes {
        let spec = CloudSpec {
            spacing: n.powf(-1.0 / D as f64),
            layout: Layout::Jittered {
                jitter: 0.25,
                seed: 1,
            },
            boundary: BoundaryMode::Fitted,
            grading: None,
        };
        let cloud = generate(&domain as &dyn Sdf<D>, &spec).unwrap();
        group.throughput(Throughput::Elements(cloud.len() as u64));
        let label = format!("{n:.0e}");
        group.bench_with_input(
            BenchmarkId::new("build_rsph1_voronoi", &label),
            &cloud,
            |b, cloud| b.iter(|| build(cloud.clone(), &domain)),
        );
        let ops = build(cloud, &domain);
        if n <= exact_up_to {
            group.bench_with_input(
                BenchmarkId::new("exact_correction", &label),
                &ops,
                |b, o| b.iter(|| correct_exact(&o.input(), None).unwrap()),
            );
        }
        group.bench_with_input(
            BenchmarkId::new("approximate_correction_1", &label),
            &ops,
            |b, o| {
                b.iter(|| correct_approximate(&o.input(), 1.0, 20_000, Solver::default()).unwrap())
            },
        );
    }
    group.finish();
}

/// The uncorrected operators of the ball of radius 0.5 centred in the unit cube (a disk in 2D)
/// with about `n` nodes: boundary points, matrix volumes, MLS.
fn embedded<const D: usize>(n: f64) -> (Discretisation<D>, PointCloud<D>)
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let domain = Ball::new(Point::<D>::repeat(0.5), 0.5).unwrap();
    let measure = if D == 2 {
        std::f64::consts::PI / 4.0
    } else {
        std::f64::consts::PI / 6.0
    };
    let lattice = CloudSpec {
        spacing: (measure / n).powf(1.0 / D as f64),
        layout: Layout::Jittered {
            jitter: 0.2,
            seed: 1,
        },
        boundary: BoundaryMode::Embedded,
        grading: None,
    };
    let cloud = generate(&domain as &dyn Sdf<D>, &lattice).unwrap();
    let kernel = Kernel::<D>::new(KernelKind::WendlandC2, 2.6 * cloud.spacing).unwrap();
    let spec = DiscretisationSpec {
        gradient: GradientKind::Mls,
        correction: CorrectionChoice::None,
        ..DiscretisationSpec::default()
    };
    let d = discretise(&cloud, Some(&lattice), &kernel, &domain, &spec).unwrap();
    (d, cloud)
}

/// Both corrections with boundary points, the exact one up to `exact_up_to` nodes.
fn bench_embedded<const D: usize>(c: &mut Criterion, nodes: &[f64], exact_up_to: f64)
where
    Dim<D>: VoronoiCellsIn<D>,
{
    let mut group = c.benchmark_group(format!("operators_embedded_{D}d"));
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    for &n in nodes {
        let (d, cloud) = embedded::<D>(n);
        assert!(
            matches!(d.boundary, BoundaryModel::Points { .. }),
            "boundary points were asked for"
        );
        let input = d.correction_input(&cloud.points);
        group.throughput(Throughput::Elements(cloud.len() as u64));
        let label = format!("{n:.0e}");
        if n <= exact_up_to {
            group.bench_function(BenchmarkId::new("exact_correction", &label), |b| {
                b.iter(|| correct_exact(&input, None).unwrap())
            });
        }
        group.bench_function(BenchmarkId::new("approximate_correction_1", &label), |b| {
            b.iter(|| {
                let r = correct_approximate(&input, 1.0, 20_000, Solver::default()).unwrap();
                assert!(r.converged);
                r
            })
        });
    }
    group.finish();
}

fn operators(c: &mut Criterion) {
    bench_dimension::<2>(c, &[1e4, 1e5], 1e5);
    bench_dimension::<3>(c, &[2e3, 1e4], 1e4);
    bench_embedded::<2>(c, &[1e4, 1e5], 1e4);
    bench_embedded::<3>(c, &[2e3, 1e4], 2e3);
}

criterion_group!(benches, operators);
criterion_main!(benches);
