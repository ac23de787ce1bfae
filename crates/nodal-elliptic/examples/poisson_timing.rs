//! Times the 2D Poisson problem of the convergence test (uncorrected MLS operator: same
//! sparsity as the corrected one) at a given node count:
//! `cargo run --release -p nodal-elliptic --example poisson_timing -- 100000`.

use std::f64::consts::PI;
use std::time::Instant;

use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal_core::geometry::Cuboid;
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::neighbours::{find_neighbours, SearchMethod};
use nodal_core::operator::{build_gradient, GradientKind, PairKernels};
use nodal_core::volume::{node_boundary_terms, voronoi_cells_2d};
use nodal_core::Point;
use nodal_elliptic::{
    solve_system, BoundarySamples, Diffusion, DirichletMethod, Discretisation, LinearSolver,
    Pattern, ScalarCondition,
};

fn main() {
    let nodes: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1e4);
    let h = 1.0 / nodes.sqrt();
    let clock = Instant::now();
    let domain = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0)).unwrap();
    let spec = CloudSpec {
        spacing: h,
        layout: Layout::Jittered {
            jitter: 0.25,
            seed: 1,
        },
        boundary: BoundaryMode::Fitted,
    };
    let points = generate(&domain, &spec).unwrap().points;
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * h).unwrap();
    let neighbours =
        find_neighbours(&points, kernel.support(), SearchMethod::CellList, true).unwrap();
    let wide = find_neighbours(&points, 3.2 * h, SearchMethod::CellList, true).unwrap();
    let cells = voronoi_cells_2d(&points, &wide, &domain).unwrap();
    let total: f64 = cells.volumes.iter().sum();
    let terms = node_boundary_terms(&points, &cells.boundary, total)
        .unwrap()
        .terms;
    let kernels = PairKernels::new(&points, &neighbours, &kernel);
    let gradient = build_gradient(
        GradientKind::Mls,
        &points,
        &neighbours,
        &kernels,
        &cells.volumes,
    )
    .unwrap();
    let boundary = BoundarySamples::at_nodes(&points, &terms);
    println!(
        "nodes {} (h = {h:.3e}), operators {:.2} s",
        points.len(),
        clock.elapsed().as_secs_f64()
    );
    let disc = Discretisation {
        points: &points,
        neighbours: &neighbours,
        volumes: &cells.volumes,
        gradient: &gradient,
        boundary: &boundary,
        spacing: h,
    };
    let conditions: Vec<ScalarCondition> = boundary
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
    let source: Vec<f64> = points.iter().map(|x| (PI * x[0]).sin()).collect();
    let problem = Diffusion {
        conductivity: 1.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let clock = Instant::now();
    let pattern = Pattern::two_ring(&neighbours);
    let t_pattern = clock.elapsed().as_secs_f64();
    let clock = Instant::now();
    let system = problem.assemble(&disc, &pattern).unwrap();
    let t_assembly = clock.elapsed().as_secs_f64();
    println!(
        "pattern {t_pattern:.3} s, assembly {t_assembly:.3} s, {} nnz ({:.1} per row)",
        system.matrix.nonzeros(),
        system.matrix.nonzeros() as f64 / system.matrix.dimension() as f64
    );
    for solver in [
        LinearSolver::Cholesky,
        LinearSolver::ConjugateGradient {
            tolerance: 1e-10,
            max_iterations: 100_000,
        },
    ] {
        let (_, report) = solve_system(&system, solver).unwrap();
        println!(
            "{:?}: {:.3} s, residual {:.2e}, iterations {:?}",
            report.method, report.seconds, report.residual_rel, report.iterations
        );
    }
}
