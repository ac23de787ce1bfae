//! Using nodal from Rust on your own points: build a cloud, search its stencils, evaluate Shepard
//! sums, and compare with a generated cloud of the same domain.
//!
//! Run with `cargo run --release --example own_points`.

use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal::core::geometry::{Ball, Sdf};
use nodal::core::kernel::{lattice_shepard_sums, Kernel, KernelKind};
use nodal::core::neighbours::{cloud_stencils, SearchMethod};
use nodal::core::Point;

/// Shepard sums `σ_i = Σ_{j ∈ N(i) ∪ {i}} V W_ij` with the volume `V = h²` on the stencils of
/// support `support_ratio · h`.
fn shepard_sums(cloud: &PointCloud<2>, support_ratio: f64) -> Vec<f64> {
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, support_ratio * cloud.spacing)
        .expect("positive support");
    let neighbours =
        cloud_stencils(cloud, kernel.support(), SearchMethod::CellList).expect("finite points");
    lattice_shepard_sums(cloud, &neighbours, &kernel).expect("a uniform cloud")
}

fn main() {
    // Your own points: a sunflower (Vogel) spiral filling the unit disk, about h apart.
    let n = 3000;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let points: Vec<Point<2>> = (0..n)
        .map(|k| {
            let r = ((k as f64 + 0.5) / n as f64).sqrt();
            let t = k as f64 * golden;
            Point::<2>::new(r * t.cos(), r * t.sin())
        })
        .collect();
    let h = (std::f64::consts::PI / n as f64).sqrt();
    let spiral = PointCloud::from_points(points, None, h).expect("finite points");

    // A generated cloud of the same disk, for comparison.
    let disk = Ball::new(Point::<2>::zeros(), 1.0).expect("positive radius");
    let layout = Layout::Jittered {
        jitter: 0.25,
        seed: 1,
    };
    let spec = CloudSpec::uniform(h, layout, BoundaryMode::Embedded);
    let jittered = generate(&disk, &spec).expect("valid spec");

    for (name, cloud) in [("sunflower", &spiral), ("jittered lattice", &jittered)] {
        let sigma = shepard_sums(cloud, 2.6);
        // Interior nodes: support entirely inside the disk.
        let interior: Vec<f64> = cloud
            .points
            .iter()
            .zip(&sigma)
            .filter(|(p, _)| disk.distance(p) < -2.6 * h)
            .map(|(_, s)| *s)
            .collect();
        let mean = interior.iter().sum::<f64>() / interior.len() as f64;
        let spread = interior
            .iter()
            .map(|s| (s - mean).abs())
            .fold(0.0, f64::max);
        println!(
            "{name:>16}: {} nodes, interior Shepard sum {mean:.4} ± {spread:.4} over {} nodes",
            cloud.len(),
            interior.len()
        );
    }
}
