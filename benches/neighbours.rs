//! Neighbour search benchmarks: cell list vs kiddo kd-tree on jittered lattices.
//!
//! Clouds: about `n` nodes of the unit box, a lattice of step `h = n^{−1/D}` jittered by up to
//! ±25 % of `h` per coordinate (`cloud::generate`), support radius `H = 2.6 h`. Every search produces
//! the full CSR stencil set of all nodes. Run with
//! `cargo bench --bench neighbours`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal_core::geometry::Cuboid;
use nodal_core::neighbours::{find_neighbours, CellList, KdTreeSearch, SearchMethod};
use nodal_core::Point;

/// Support radius in units of the spacing.
const SUPPORT: f64 = 2.6;

/// About `n` nodes of a ±25 % jittered lattice filling the unit box (nodal's own generator).
fn jittered_lattice<const D: usize>(n: usize) -> (Vec<Point<D>>, f64) {
    let h = (n as f64).powf(-1.0 / D as f64);
    let domain = Cuboid::new(Point::<D>::zeros(), Point::<D>::repeat(1.0)).expect("unit box");
    let layout = Layout::Jittered {
        jitter: 0.25,
        seed: 1,
    };
    let spec = CloudSpec::uniform(h, layout, BoundaryMode::Embedded);
    (generate(&domain, &spec).expect("valid spec").points, h)
}

/// All benches of one cloud.
fn bench_cloud<const D: usize>(c: &mut Criterion, n: usize) {
    let (points, h) = jittered_lattice::<D>(n);
    let n = points.len();
    let radius = SUPPORT * h;
    let name = format!("neighbours_{D}d_{n}");
    let list = CellList::new(&points, radius).expect("valid cloud");
    let tree = KdTreeSearch::new(&points, radius).expect("valid cloud");
    let reference = list.neighbours(&points);
    assert_eq!(
        reference,
        tree.par_neighbours(),
        "cell list and kd-tree disagree"
    );
    println!(
        "{name}: {n} points, {} directed pairs, mean neighbour count {:.2}, {} cells",
        reference.pair_count(),
        reference.pair_count() as f64 / n as f64,
        list.cell_count()
    );

    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .throughput(Throughput::Elements(n as u64));
    group.bench_function("cell_list_build", |b| {
        b.iter(|| CellList::new(black_box(&points), radius))
    });
    group.bench_function("cell_list_search_serial", |b| {
        b.iter(|| list.neighbours(black_box(&points)))
    });
    group.bench_function("cell_list_search_parallel", |b| {
        b.iter(|| list.par_neighbours(black_box(&points)))
    });
    group.bench_function("kdtree_build_serial", |b| {
        b.iter(|| KdTreeSearch::new(black_box(&points), radius))
    });
    group.bench_function("kdtree_build_parallel", |b| {
        b.iter(|| KdTreeSearch::par_new(black_box(&points), radius))
    });
    group.bench_function("kdtree_search_serial", |b| b.iter(|| tree.neighbours()));
    group.bench_function("kdtree_search_parallel", |b| {
        b.iter(|| tree.par_neighbours())
    });
    for (method, parallel) in [
        (SearchMethod::CellList, false),
        (SearchMethod::CellList, true),
        (SearchMethod::KdTree, false),
        (SearchMethod::KdTree, true),
    ] {
        let id = format!(
            "{method:?}_{}",
            if parallel { "parallel" } else { "serial" }
        );
        group.bench_function(BenchmarkId::new("find_neighbours", id), |b| {
            b.iter(|| find_neighbours(black_box(&points), radius, method, parallel))
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_cloud::<2>(c, 100_000);
    bench_cloud::<2>(c, 1_000_000);
    bench_cloud::<3>(c, 100_000);
}

criterion_group!(neighbours, benches);
criterion_main!(neighbours);
