//! Surface geometry: building the solid of a 1e5-triangle surface (its bounding-volume
//! hierarchy and pseudo-normals) and 1e6 signed-distance evaluations on it, on all threads.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nodal::core::geometry::{Sdf, SurfaceMesh};
use nodal::core::Point;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

#[path = "../tests/common/surfaces.rs"]
#[allow(dead_code)]
mod surfaces;

fn surface_mesh(c: &mut Criterion) {
    // 320 × 160 quads: 102 400 triangles.
    let torus = surfaces::torus([0.0; 3], 0.6, 0.25, 320, 160);
    let build = || SurfaceMesh::new(torus.vertices.clone(), torus.triangles.clone()).unwrap();
    let mesh = build();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let points: Vec<Point<3>> = (0..1_000_000)
        .map(|_| {
            Point::<3>::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-0.4..0.4),
            )
        })
        .collect();
    let mut g = c.benchmark_group("surface_mesh");
    g.sample_size(10);
    g.throughput(Throughput::Elements(torus.triangles.len() as u64));
    g.bench_function("build_1e5_triangles", |b| b.iter(build));
    g.throughput(Throughput::Elements(points.len() as u64));
    g.bench_function("distance_1e6_points", |b| {
        b.iter(|| {
            points
                .par_iter()
                .map(|x| mesh.distance(x))
                .filter(|d| *d < 0.0)
                .count()
        })
    });
    g.finish();
}

criterion_group!(benches, surface_mesh);
criterion_main!(benches);
