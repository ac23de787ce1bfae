//! Volume derivatives `∂V_i/∂x_j` on fitted, ±25 % jittered unit squares (Wendland C4,
//! H = 2.6 h): Shepard and Voronoi at about 1e4 nodes, partition-of-unity volumes (which
//! integrate MLS shape functions and their derivatives on a 4 × 3 Gauss grid) at about 2e3.
//! Run with `cargo bench --bench volumes`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal::core::geometry::Cuboid;
use nodal::core::kernel::{Kernel, KernelKind, PairKernels};
use nodal::core::neighbours::{cloud_stencils, find_neighbours, SearchMethod};
use nodal::core::volume::{
    partition_volumes, shepard_derivatives, shepard_volumes, voronoi_derivatives_2d,
    IntegrationGrid,
};
use nodal::core::Point;

fn square_cloud(nodes: f64) -> (Cuboid<2>, PointCloud<2>) {
    let square = Cuboid::new(Point::<2>::zeros(), Point::repeat(1.0)).unwrap();
    let layout = Layout::Jittered {
        jitter: 0.25,
        seed: 1,
    };
    let spec = CloudSpec::uniform(nodes.powf(-0.5), layout, BoundaryMode::Fitted);
    let cloud = generate(&square, &spec).unwrap();
    (square, cloud)
}

fn volumes(c: &mut Criterion) {
    let mut group = c.benchmark_group("volume_derivatives_2d");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    let (square, cloud) = square_cloud(1e4);
    let kernel = Kernel::<2>::new(KernelKind::WendlandC4, 2.6 * cloud.spacing).unwrap();
    let nb = cloud_stencils(&cloud, kernel.support(), SearchMethod::CellList).unwrap();
    group.throughput(Throughput::Elements(cloud.len() as u64));
    group.bench_function(BenchmarkId::new("shepard", "1e4"), |b| {
        b.iter(|| {
            let pk = PairKernels::new(&cloud.points, &nb, &kernel);
            let v = shepard_volumes(&nb, &pk);
            shepard_derivatives(&nb, &pk, &v)
        })
    });
    group.bench_function(BenchmarkId::new("voronoi", "1e4"), |b| {
        b.iter(|| voronoi_derivatives_2d(&cloud.points, &nb, &square).unwrap())
    });
    let (square, cloud) = square_cloud(2e3);
    let kernel = Kernel::<2>::new(KernelKind::WendlandC4, 2.6 * cloud.spacing).unwrap();
    let reach = 2.0 * kernel.support() * (1.0 + 1e-9);
    let wide = find_neighbours(&cloud.points, reach, SearchMethod::CellList, true).unwrap();
    group.throughput(Throughput::Elements(cloud.len() as u64));
    group.bench_function(BenchmarkId::new("partition_of_unity_4x3", "2e3"), |b| {
        b.iter(|| {
            let grid = IntegrationGrid::default();
            partition_volumes(
                &cloud.points,
                &wide,
                &kernel,
                &square,
                cloud.spacing,
                grid,
                &[],
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, volumes);
criterion_main!(benches);
