//! Static solves with the operators of partition-of-unity volumes (`docs/theory.md` §5): the dual
//! gradient of `V_i = ∫_Ω φ_i` as the gradient, and the boundary data integrated against the
//! same shape functions on a quadrature of `∂Ω` ([`BoundarySamples::interpolated`], Nitsche
//! Dirichlet). The only error left on a
//! linear field is the integration grid's: the patch test passes to round-off on a fine grid
//! and fails measurably on a coarse one.

use std::f64::consts::PI;

use nodal_core::cloud::{generate, BoundaryMode, CloudSpec, Layout, PointCloud};
use nodal_core::discretise::{
    discretise, BoundaryChoice, CorrectionChoice, Discretisation, DiscretisationSpec, VolumeChoice,
};
use nodal_core::geometry::{Cuboid, Sdf};
use nodal_core::kernel::{Kernel, KernelKind};
use nodal_core::operator::GradientKind;
use nodal_core::volume::IntegrationGrid;
use nodal_core::Point;
use nodal_elliptic::norms::{relative_h1_seminorm, relative_l2};
use nodal_elliptic::{
    solve, BoundarySamples, Diffusion, DirichletMethod, LinearSolver, ScalarCondition,
};

/// Support over spacing.
const SUPPORT_RATIO: f64 = 2.6;

struct Setup {
    domain: Cuboid<2>,
    cloud: PointCloud<2>,
    kernel: Kernel<2>,
    operators: Discretisation<2>,
}

fn setup(h: f64, grid: IntegrationGrid) -> Setup {
    let square = Cuboid::new(Point::<2>::zeros(), Point::repeat(1.0)).unwrap();
    let layout = Layout::Jittered {
        jitter: 0.25,
        seed: 13,
    };
    let cloud = generate(
        &square,
        &CloudSpec::uniform(h, layout, BoundaryMode::Fitted),
    )
    .unwrap();
    let kernel = Kernel::<2>::new(KernelKind::WendlandC4, SUPPORT_RATIO * h).unwrap();
    let spec = DiscretisationSpec {
        gradient: GradientKind::Volume,
        volumes: VolumeChoice::Integrated(grid),
        correction: CorrectionChoice::None,
        boundary: BoundaryChoice::Nodes,
        ..DiscretisationSpec::default()
    };
    let operators = discretise(&cloud, None, &kernel, &square, &spec).unwrap();
    Setup {
        domain: square,
        cloud,
        kernel,
        operators,
    }
}

/// Solves `−Δu = source` with the conditions `condition(y, n)` on the points of an 8-point
/// Gauss–Legendre quadrature of `∂Ω` on pieces of length `h/8`, sampled by the shape
/// functions of the volumes; Dirichlet by Nitsche. Returns `u_i`.
fn solve_with(
    s: &Setup,
    source: &[f64],
    condition: impl Fn(&Point<2>, &Point<2>) -> ScalarCondition,
) -> Vec<f64> {
    let quadrature = s
        .domain
        .boundary_quadrature(s.cloud.spacing / 8.0, 8)
        .unwrap();
    let neighbours = &s.operators.neighbours;
    let samples =
        BoundarySamples::interpolated(&s.cloud.points, neighbours, &s.kernel, &quadrature, &[])
            .unwrap();
    let conditions: Vec<ScalarCondition> = (0..samples.len())
        .map(|b| condition(&samples.position[b], &samples.normal[b]))
        .collect();
    let disc = nodal_elliptic::Discretisation::from_core(&s.cloud, &s.operators, &samples);
    let problem = Diffusion {
        conductivity: 1.0,
        source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Nitsche { penalty: 20.0 },
    };
    solve(&problem, &disc, LinearSolver::Cholesky).unwrap().u
}

/// `max |u_i − u(x_i)| / max |u(x_i)|` of the linear field `u = 1 + 2x − 3y`, Dirichlet on all
/// of `∂Ω`.
fn patch_error(h: f64, grid: IntegrationGrid) -> f64 {
    let s = setup(h, grid);
    let slope = Point::<2>::from([2.0, -3.0]);
    let exact = |x: &Point<2>| 1.0 + slope.dot(x);
    let source = vec![0.0; s.cloud.len()];
    let u = solve_with(&s, &source, |y, _| ScalarCondition::Dirichlet(exact(y)));
    let scale = s
        .cloud
        .points
        .iter()
        .map(|x| exact(x).abs())
        .fold(0.0, f64::max);
    let error = u
        .iter()
        .zip(&s.cloud.points)
        .map(|(u, x)| (u - exact(x)).abs())
        .fold(0.0, f64::max);
    error / scale
}

/// The patch test with partition-of-unity volumes (`h = 1/8`, 25 % jitter, Dirichlet on all of
/// `∂Ω`): below 1e-9 with 4 cells per spacing and an 8-point rule, and far off on coarse grids,
/// where the volumes' quadrature no longer matches the boundary integral of the shape
/// functions. Measured (cells per spacing × rule): 1×1 1.1e-1, 2×2 7.3e-4, 4×8 2.5e-10; with
/// Neumann data and one pinned node instead: 1×2 4.0e-2, 2×3 7.1e-5, 4×3 1.4e-7, 4×4 2.2e-8,
/// 4×5 3.8e-9, 4×6 1.3e-9, 8×4 3.2e-10, 8×6 1.6e-11.
#[test]
fn partition_volume_patch_test_passes_on_a_fine_grid_only() {
    let error = |cells_per_spacing, order| {
        patch_error(
            0.125,
            IntegrationGrid {
                cells_per_spacing,
                order,
            },
        )
    };
    let (fine, coarse, coarsest) = (error(4, 8), error(2, 2), error(1, 1));
    println!("patch test: 4x8 {fine:.3e}, 2x2 {coarse:.3e}, 1x1 {coarsest:.3e}");
    assert!(fine <= 1e-9, "fine grid: {fine:.3e}");
    assert!(coarse >= 1e-4, "2x2 grid: {coarse:.3e}");
    assert!(coarsest >= 1e-2, "1x1 grid: {coarsest:.3e}");
}

fn poisson_exact(x: &Point<2>) -> f64 {
    (PI * x[0]).sin() * x[1].exp() + x[0] * x[1]
}

fn poisson_gradient(x: &Point<2>) -> Point<2> {
    Point::<2>::from([
        PI * (PI * x[0]).cos() * x[1].exp() + x[1],
        (PI * x[0]).sin() * x[1].exp() + x[0],
    ])
}

/// `(L2, H1 seminorm)` relative errors of `u = sin(πx) eʸ + xy`, Dirichlet on `x = 0`
/// (Nitsche), Neumann `∇u·n` elsewhere.
fn poisson_errors(h: f64, grid: IntegrationGrid) -> (f64, f64) {
    let s = setup(h, grid);
    let source: Vec<f64> = s
        .cloud
        .points
        .iter()
        .map(|x| (PI * PI - 1.0) * (PI * x[0]).sin() * x[1].exp())
        .collect();
    let u = solve_with(&s, &source, |y, n| {
        if y[0] < 1e-12 {
            ScalarCondition::Dirichlet(poisson_exact(y))
        } else {
            ScalarCondition::Neumann(poisson_gradient(y).dot(n))
        }
    });
    let exact: Vec<f64> = s.cloud.points.iter().map(poisson_exact).collect();
    let volumes = &s.operators.volumes;
    let gradient = s.operators.gradient.apply(&s.operators.neighbours, &u);
    let exact_gradient: Vec<Point<2>> = s.cloud.points.iter().map(poisson_gradient).collect();
    (
        relative_l2(volumes, &u, &exact),
        relative_h1_seminorm(volumes, &gradient, &exact_gradient),
    )
}

/// Convergence of Poisson with partition-of-unity volumes against the integration grid, over
/// `h = 0.1 … 0.0125` (`cargo test --release -p nodal-elliptic --test partition_volumes --
/// --ignored --nocapture` prints the table). Measured: with 2×3 and 4×4 grids (identical to
/// 4 digits) L2 5.62e-2, 2.94e-2, 9.67e-3, 2.33e-3 and H1 7.09e-2, 4.63e-2, 2.68e-2, 1.30e-2
/// (local rates 0.93, 1.60, 2.05 and 0.61, 0.79, 1.05: optimal once `h ≤ 0.025`); on the 1×1
/// grid the H1 error does not converge (1.96e-1 … 2.48e-1) and L2 stalls near 7e-2.
#[test]
#[ignore = "convergence study, about a minute in release"]
fn poisson_with_partition_volumes_converges_when_the_grid_is_fine_enough() {
    let spacings: [f64; 4] = [0.1, 0.05, 0.025, 0.0125];
    let grids = [(1, 1), (1, 2), (2, 3), (4, 4)];
    let mut last_rates = Vec::new();
    for (cells, order) in grids {
        let grid = IntegrationGrid {
            cells_per_spacing: cells,
            order,
        };
        let errors: Vec<(f64, f64)> = spacings.iter().map(|&h| poisson_errors(h, grid)).collect();
        for (h, (l2, h1)) in spacings.iter().zip(&errors) {
            println!("grid {cells}x{order}: h {h}: L2 {l2:.3e}, H1 {h1:.3e}");
        }
        let n = errors.len() - 1;
        let ratio = (spacings[n - 1] / spacings[n]).ln();
        let l2 = (errors[n - 1].0 / errors[n].0).ln() / ratio;
        let h1 = (errors[n - 1].1 / errors[n].1).ln() / ratio;
        println!("grid {cells}x{order}: local rates over the last halving: L2 {l2:.2}, H1 {h1:.2}");
        last_rates.push((l2, h1));
    }
    let (coarse_l2, coarse_h1) = last_rates[0];
    let (fine_l2, fine_h1) = last_rates[last_rates.len() - 1];
    assert!(
        fine_l2 > 1.8 && fine_h1 > 0.9,
        "fine grid: {fine_l2:.2} {fine_h1:.2}"
    );
    assert!(
        coarse_l2 < 1.0 && coarse_h1 < 0.5,
        "1x1 grid: {coarse_l2:.2} {coarse_h1:.2}"
    );
}
