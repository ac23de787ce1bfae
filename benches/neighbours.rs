//! Neighbour search benchmarks: cell list vs kiddo kd-tree on jittered lattices.
//!
//! Clouds: `n` points of the lattice `h·ℤ^D` (first `n` of a `⌈n^{1/D}⌉^D` block), each
//! coordinate jittered by up to ±25 % of `h`, support radius `H = 2.6 h`. Every search produces
//! the full CSR stencil set of all nodes. Run with
//! `cargo bench --bench neighbours`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal_core::neighbours::{find_neighbours, CellList, KdTreeSearch, SearchMethod};
use nodal_core::Point;

/// Lattice spacing.
const H_SPACING: f64 = 1.0;
/// Support radius in units of the spacing.
const SUPPORT: f64 = 2.6;

/// SplitMix64, uniform in `[0, 1)`: a simple deterministic generator.
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1_u64 << 53) as f64
}

/// `n` points of a jittered lattice (±25 % of `h`) in lattice order.
fn jittered_lattice<const D: usize>(n: usize) -> Vec<Point<D>> {
    let side = (n as f64).powf(1.0 / D as f64).ceil() as usize;
    let mut state = 0x5EED;
    (0..n)
        .map(|mut flat| {
            Point::<D>::from_fn(|_, _| {
                let i = flat % side;
                flat /= side;
                (i as f64 + 0.25 * (2.0 * splitmix(&mut state) - 1.0)) * H_SPACING
            })
        })
        .collect()
}

/// All benches of one cloud.
fn bench_cloud<const D: usize>(c: &mut Criterion, n: usize) {
    let points = jittered_lattice::<D>(n);
    let radius = SUPPORT * H_SPACING;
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
