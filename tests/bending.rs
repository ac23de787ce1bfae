//! Thin bodies with few particles across: the 3D cantilever five particles thick with the
//! quadratically consistent MLS2 gradient, against Euler–Bernoulli (release, ignored by
//! default: `cargo test --release --test bending -- --ignored`). The 2D plate at four and five
//! across runs through the library (`crates/nodal-dynamics/tests/plate.rs`).

mod common;

use common::{read_json, run_case, run_summary, stderr};

/// Euler–Bernoulli first period of `cases/cantilever_3d.toml`: `ω² = E t² k⁴ / (12 ρ)`,
/// `kL = 1.8751`.
fn euler_bernoulli_period() -> f64 {
    let (young, thickness, density, length) = (2.0e6, 0.02, 1000.0, 0.2_f64);
    let k = 1.875_104_068_711_961 / length;
    let omega = (young * thickness * thickness * k.powi(4) / (12.0 * density)).sqrt();
    2.0 * std::f64::consts::PI / omega
}

/// The time mean of column `column` of a `probes.csv` over the whole periods of its
/// oscillation about that mean (between the first and the last upward crossing), by the
/// trapezoidal rule; the mean is refined a few times since the crossings depend on it.
fn mean_over_whole_periods(csv: &str, column: &str) -> f64 {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (time, value) = (at("time"), at(column));
    let samples: Vec<(f64, f64)> = lines
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            (f[time], f[value])
        })
        .collect();
    let mut mean = samples.iter().map(|s| s.1).sum::<f64>() / samples.len() as f64;
    for _ in 0..5 {
        let upward: Vec<usize> = (1..samples.len())
            .filter(|&i| samples[i - 1].1 < mean && samples[i].1 >= mean)
            .collect();
        let (first, last) = (upward[0], upward[upward.len() - 1]);
        assert!(last > first, "fewer than two upward crossings");
        let area: f64 = samples[first..=last]
            .windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
            .sum();
        mean = area / (samples[last].0 - samples[first].0);
    }
    mean
}

/// Five particles through the section of a 3D cantilever: with MLS2 and the exact correction
/// its first period is within 5 % of Euler–Bernoulli and, loaded by gravity, it oscillates
/// about a sag within 5 % of the static `δ = ρ g L⁴ · 12 / (8 E t²)`; the energy balance holds
/// as on the plate. Measured: period +2.9 %, sag +3.9 % (corrected RSPH1: +15.3 %, +30 %).
#[test]
#[ignore = "validation: the 3D cantilever twice, 1 min in release"]
fn a_cantilever_five_particles_thick_bends_right_in_3d_with_mls2() {
    let s = run_summary("cases/cantilever_3d.toml", &[]);
    let m = &s["metrics"];
    let period = m["probe_tip_period"].as_f64().unwrap();
    let error = period / euler_bernoulli_period() - 1.0;
    eprintln!("cantilever 3D, MLS2: period {period:.5} s, {error:+.4} against Euler–Bernoulli");
    assert!(error.abs() <= 0.05, "period {period}: {error}");
    let drift = m["energy_drift_rel"].as_f64().unwrap();
    assert!(drift <= 1e-4, "energy drift {drift}");

    let gravity = 0.1;
    let (o, _keep, dir) = run_case(
        "cases/cantilever_3d.toml",
        &[
            "--set",
            "dynamics.initial_velocity.wave_fraction=0",
            "--set",
            &format!("dynamics.gravity=[0.0, {}, 0.0]", -gravity),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("probes.csv")).unwrap();
    let sag = -mean_over_whole_periods(&csv, "tip_uy");
    let beam = 1000.0 * gravity * 0.2_f64.powi(4) * 12.0 / (8.0 * 2.0e6 * 0.02 * 0.02);
    let error = sag / beam - 1.0;
    eprintln!("cantilever 3D, MLS2: sag {sag:.4e}, {error:+.4} against {beam:.4e}");
    assert!(error.abs() <= 0.05, "sag {sag} against {beam}: {error}");
    let drift = read_json(&dir.join("summary.json"))["metrics"]["energy_drift_rel"]
        .as_f64()
        .unwrap();
    assert!(drift <= 1e-4, "energy drift under gravity {drift}");
}
