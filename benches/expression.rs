//! User expressions: `eval` and `eval_jet` of `sin(pi*x)*exp(y) + x*y` over 1e5 points of the
//! unit cube, against the same formula written in Rust. Run with
//! `cargo bench --bench expression`; the throughput line gives the time per evaluation.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nodal::core::expression::Expression;

const SOURCE: &str = "sin(pi*x)*exp(y) + x*y";
const POINTS: usize = 100_000;

/// `POINTS` points of `[0, 1]³` (a Weyl sequence: deterministic and well spread), `t = 0`.
fn points() -> Vec<[f64; 4]> {
    let alpha = [
        0.754_877_666_246_692_7,
        0.569_840_290_998_053_2,
        0.424_874_039_1,
    ];
    (0..POINTS)
        .map(|i| {
            let s = |a: f64| (0.5 + a * i as f64).fract();
            [s(alpha[0]), s(alpha[1]), s(alpha[2]), 0.0]
        })
        .collect()
}

fn expressions(c: &mut Criterion) {
    let f = Expression::parse(SOURCE).unwrap();
    let points = points();
    let mut g = c.benchmark_group("expression");
    g.throughput(Throughput::Elements(POINTS as u64));
    g.bench_function("eval", |b| {
        b.iter(|| points.iter().map(|&p| f.eval(black_box(p))).sum::<f64>())
    });
    g.bench_function("eval_jet", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|&p| f.eval_jet(black_box(p)).laplacian())
                .sum::<f64>()
        })
    });
    g.bench_function("native_rust", |b| {
        b.iter(|| {
            points
                .iter()
                .map(|&p| {
                    let [x, y, ..] = black_box(p);
                    (std::f64::consts::PI * x).sin() * y.exp() + x * y
                })
                .sum::<f64>()
        })
    });
    g.finish();
}

criterion_group!(benches, expressions);
criterion_main!(benches);
