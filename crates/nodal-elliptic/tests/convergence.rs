//! Convergence of Poisson on the fitted jittered unit square (`docs/theory.md` §3 prototype):
//! `u = sin(πx) eʸ + xy`, `s = −Δu = (π² − 1) sin(πx) eʸ`, Dirichlet on `x = 0`, Neumann
//! `g = ∇u·n_b` elsewhere.

mod common;

use std::f64::consts::PI;

use common::fitted_box;
use nodal_core::operator::GradientKind;
use nodal_core::Point;
use nodal_elliptic::norms::{relative_h1_seminorm, relative_l2};
use nodal_elliptic::{solve, Diffusion, DirichletMethod, LinearSolver, ScalarCondition};

fn exact(x: &Point<2>) -> f64 {
    (PI * x[0]).sin() * x[1].exp() + x[0] * x[1]
}

fn exact_gradient(x: &Point<2>) -> Point<2> {
    Point::<2>::from([
        PI * (PI * x[0]).cos() * x[1].exp() + x[1],
        (PI * x[0]).sin() * x[1].exp() + x[0],
    ])
}

/// `(L2, H1 seminorm)` relative errors at spacing `h`.
fn errors(h: f64, kind: GradientKind, corrected: bool) -> (f64, f64) {
    let f = fitted_box::<2>(h, 11, kind, corrected);
    let b = &f.boundary;
    let conditions: Vec<ScalarCondition> = (0..b.len())
        .map(|s| {
            let x = &b.position[s];
            if x[0] < 1e-9 {
                ScalarCondition::Dirichlet(exact(x))
            } else {
                ScalarCondition::Neumann(exact_gradient(x).dot(&b.normal[s]))
            }
        })
        .collect();
    let source: Vec<f64> = f
        .cloud
        .points
        .iter()
        .map(|x| (PI * PI - 1.0) * (PI * x[0]).sin() * x[1].exp())
        .collect();
    let problem = Diffusion {
        conductivity: 1.0,
        source: &source,
        conditions: &conditions,
        dirichlet: DirichletMethod::Strong,
    };
    let solution = solve(&problem, &f.disc(), LinearSolver::Cholesky).unwrap();
    let u: Vec<f64> = f.cloud.points.iter().map(exact).collect();
    let g: Vec<Point<2>> = f.cloud.points.iter().map(exact_gradient).collect();
    (
        relative_l2(&f.operators.volumes, &solution.u, &u),
        relative_h1_seminorm(&f.operators.volumes, &solution.gradient, &g),
    )
}

fn rates(kind: GradientKind, corrected: bool, spacings: &[f64]) -> (Vec<(f64, f64)>, f64, f64) {
    let e: Vec<(f64, f64)> = spacings
        .iter()
        .map(|&h| errors(h, kind, corrected))
        .collect();
    let n = spacings.len() - 1;
    let ratio = (spacings[0] / spacings[n]).ln();
    let l2 = (e[0].0 / e[n].0).ln() / ratio;
    let h1 = (e[0].1 / e[n].1).ln() / ratio;
    for (h, (a, b)) in spacings.iter().zip(&e) {
        println!("{kind:?} corrected={corrected} h={h}: L2 {a:.3e}  H1 {b:.3e}");
    }
    println!("{kind:?} corrected={corrected}: L2 rate {l2:.2}, H1 rate {h1:.2}");
    (e, l2, h1)
}

const SPACINGS: [f64; 4] = [0.1, 0.05, 0.025, 0.0125];

/// Measured (seed 11): corrected MLS L2 1.43e-1, 6.17e-2, 1.55e-2, 4.13e-3 (rate 1.71), H1 rate
/// 0.85; corrected RSPH1 L2 rate 1.57, H1 0.82; uncorrected L2 rates 0.30 (MLS) and 0.04 (RSPH1),
/// H1 rates ≤ 0. About 3 s at opt-level 1.
#[test]
fn corrected_operators_converge_and_uncorrected_do_not() {
    for kind in [GradientKind::Mls, GradientKind::Rsph1] {
        let (_, l2, h1) = rates(kind, true, &SPACINGS);
        assert!(l2 > 1.4, "{kind:?} corrected L2 rate {l2:.2}");
        assert!(h1 > 0.7, "{kind:?} corrected H1 rate {h1:.2}");
        let (_, l2_raw, h1_raw) = rates(kind, false, &SPACINGS);
        assert!(l2_raw < 0.5, "{kind:?} uncorrected L2 rate {l2_raw:.2}");
        assert!(h1_raw < 0.3, "{kind:?} uncorrected H1 rate {h1_raw:.2}");
    }
}
