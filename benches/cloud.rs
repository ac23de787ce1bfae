//! Cloud generation: jittered lattices (embedded and fitted) and Poisson-disk sampling of the
//! unit square / cube, at about 1e5 and 1e6 nodes in 2D and 1e5 in 3D.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal::core::geometry::{Cuboid, Sdf};
use nodal::core::Point;

fn bench_domain<const D: usize>(
    c: &mut Criterion,
    group: &str,
    nodes: &[f64],
    layouts: &[(&str, Layout, BoundaryMode)],
) {
    let domain = Cuboid::new(Point::<D>::zeros(), Point::<D>::repeat(1.0)).unwrap();
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    for &n in nodes {
        let h = n.powf(-1.0 / D as f64);
        for (name, layout, boundary) in layouts {
            let spec = CloudSpec {
                spacing: h,
                layout: *layout,
                boundary: *boundary,
                grading: None,
            };
            let count = generate(&domain as &dyn Sdf<D>, &spec).unwrap().len();
            g.throughput(Throughput::Elements(count as u64));
            g.bench_with_input(
                BenchmarkId::new(*name, format!("{n:.0e}")),
                &spec,
                |b, spec| b.iter(|| generate(&domain as &dyn Sdf<D>, spec).unwrap()),
            );
        }
    }
    g.finish();
}

fn clouds(c: &mut Criterion) {
    let jittered = Layout::Jittered {
        jitter: 0.25,
        seed: 1,
    };
    let layouts = [
        ("jittered_embedded", jittered, BoundaryMode::Embedded),
        ("jittered_fitted", jittered, BoundaryMode::Fitted),
        (
            "poisson_disk",
            Layout::PoissonDisk { seed: 1 },
            BoundaryMode::Embedded,
        ),
    ];
    bench_domain::<2>(c, "cloud_2d", &[1e5], &layouts);
    bench_domain::<2>(c, "cloud_2d", &[1e6], &layouts[..2]);
    bench_domain::<3>(c, "cloud_3d", &[1e5], &layouts);
}

criterion_group!(benches, clouds);
criterion_main!(benches);
