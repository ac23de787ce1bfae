//! The measured cost of the approximate correction against the exact one (ignored: run with
//! `cargo test --release -p nodal-core approximate_versus_exact_table -- --ignored --nocapture`).

use std::time::Instant;

use super::approximate::{solvers, Case};
use super::*;

/// One table cell: seconds and iterations to reach `tolerance`.
fn cell<const D: usize>(case: &Case<D>, tolerance: f64, solver: Solver) -> String {
    let start = Instant::now();
    let r = case.correct(tolerance, 20_000, solver);
    let seconds = start.elapsed().as_secs_f64();
    let reached = if r.converged { "" } else { ", not reached" };
    format!("{seconds:.3} ({}{reached})", r.iterations.unwrap())
}

/// Rows of the table for one cloud; the `1e-6 × before` column only if `deep`.
fn rows<const D: usize>(h: f64, kind: GradientKind, deep: bool) {
    let case = Case::<D>::new(h, 1, kind);
    let s = &case.setup;
    let before = compatibility(&case.c, &s.volumes).l2;
    let start = Instant::now();
    let exact = correct_exact(&case.input(), None).unwrap();
    let exact_seconds = start.elapsed().as_secs_f64();
    drop(exact);
    for solver in solvers() {
        let deep_cell = if deep {
            cell(&case, 1e-6 * before, solver)
        } else {
            "—".to_string()
        };
        println!(
            "| {D}D {kind} | {h} | {} | {before:.1} | {exact_seconds:.3} | {:?} {:?} | {} | {} | {deep_cell} |",
            s.cloud.len(),
            solver.method,
            solver.preconditioner,
            cell(&case, 1.0, solver),
            cell(&case, 0.1, solver),
        );
    }
}

#[test]
#[ignore = "timing table, run in release"]
fn approximate_versus_exact_table() {
    println!("| cloud | h | N | ‖∇*1‖ before | exact s | solver | ≤ 1: s (it) | ≤ 0.1: s (it) | ≤ 1e-6×before: s (it) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for kind in [GradientKind::Rsph1, GradientKind::Mls] {
        for h in [0.05, 0.025, 0.0125, 0.00625] {
            rows::<2>(h, kind, h >= 0.025);
        }
    }
    for h in [0.1, 0.05] {
        rows::<3>(h, GradientKind::Rsph1, false);
    }
}
