//! A static patch test through the library alone: plane-strain linear elasticity on a ±25 %
//! jittered unit square, the affine displacement `u*(x) = c + G x` prescribed on the whole
//! boundary and no body force. With a linearly consistent gradient that is also compatible
//! (`Σ_i V_i a_ij = Γ_j`, the exact correction, `docs/theory.md` §1, §3), the discrete solution
//! is `u*` at every node to round-off; the program checks that the largest nodal error, over
//! the largest displacement, is below 1e-10 and fails otherwise.
//!
//! Run with `cargo run --release --example patch_test`.

use std::error::Error;

use nodal::core::cloud::{generate, BoundaryMode, CloudSpec, Layout};
use nodal::core::discretise::{discretise, DiscretisationSpec};
use nodal::core::geometry::Cuboid;
use nodal::core::kernel::{Kernel, KernelKind};
use nodal::core::Point;
use nodal::elliptic::norms::max_relative_vector;
use nodal::elliptic::{
    solve, BoundarySamples, DirichletMethod, Discretisation, Elasticity, LinearElasticity,
    LinearSolver, Material, VectorCondition,
};

/// The largest relative nodal error the check accepts.
const TOLERANCE: f64 = 1e-10;

/// `u*(x) = c + G x`.
fn exact(x: &Point<2>) -> Point<2> {
    Point::<2>::new(
        0.1 + 0.01 * x[0] + 0.002 * x[1],
        -0.05 - 0.003 * x[0] + 0.004 * x[1],
    )
}

fn main() -> Result<(), Box<dyn Error>> {
    // The cloud: a fitted, jittered lattice of spacing h on the unit square.
    let h = 0.05;
    let square = Cuboid::new(Point::<2>::zeros(), Point::<2>::repeat(1.0))?;
    let lattice = CloudSpec::uniform(
        h,
        Layout::Jittered {
            jitter: 0.25,
            seed: 7,
        },
        BoundaryMode::Fitted,
    );
    let cloud = generate(&square, &lattice)?;

    // The operators: Wendland C2 at H = 2.6 h, Voronoi volumes, RSPH1, exactly corrected.
    let kernel = Kernel::<2>::new(KernelKind::WendlandC2, 2.6 * h)?;
    let spec = DiscretisationSpec::default();
    let operators = discretise(&cloud, Some(&lattice), &kernel, &square, &spec)?;

    // The static problem on them: u = u* on every boundary sample.
    let samples = BoundarySamples::from_core(&cloud, &operators, &kernel, &square, &spec)?;
    let disc = Discretisation::from_core(&cloud, &operators, &samples);
    let conditions: Vec<VectorCondition<2>> = samples
        .position
        .iter()
        .map(|x| VectorCondition::displacement(exact(x)))
        .collect();
    let body_force = vec![Point::<2>::zeros(); cloud.len()];
    let problem = LinearElasticity {
        material: Material {
            young: 200.0,
            poisson: 0.3,
            model: Elasticity::PlaneStrain,
        },
        body_force: &body_force,
        conditions: &conditions,
        // Strong on a fitted cloud, whose samples sit on its nodes.
        dirichlet: DirichletMethod::default_for(&operators, &samples, 20.0),
    };
    let solution = solve(&problem, &disc, LinearSolver::Auto)?;

    let u_exact: Vec<Point<2>> = cloud.points.iter().map(exact).collect();
    let error = max_relative_vector(&solution.u, &u_exact);
    println!(
        "patch test: {} nodes, {} boundary samples ({:?} Dirichlet), {} unknowns: max |u - u*| / max |u*| = {error:.3e}",
        cloud.len(),
        samples.len(),
        problem.dirichlet,
        solution.report.unknowns,
    );
    if error.is_nan() || error >= TOLERANCE {
        return Err(format!(
            "the patch test failed: error {error:.3e} is not below {TOLERANCE:.0e}"
        )
        .into());
    }
    println!("passed: below {TOLERANCE:.0e}");
    Ok(())
}
