//! J2 plasticity through the binary: the energy balance of a plate that yields, closed by the
//! plastic work; the frames and metrics that report it; thread-count determinism; and the
//! plasticity keys refused; restarts bit for bit (the balance and the restarts in release:
//! `cargo test --release --test plasticity -- --ignored`). The return map's own tests are in
//! `crates/nodal-dynamics/src/plasticity.rs`.

mod common;

#[cfg(unix)]
use common::restart::{restarts_bit_for_bit, UPDATED_LAGRANGIAN};
use common::{nodal, read_json, run_case, stderr};

/// The oscillating plate (E = 2 MPa) with a yield stress of 10 kPa and H = 100 kPa: most of
/// its energy goes into plastic work within a few periods.
const PLASTIC: &[&str] = &[
    "--set",
    "dynamics.material=\"hencky\"",
    "--set",
    "dynamics.plasticity={ yield_stress = 1.0e4, hardening_modulus = 1.0e5 }",
];

#[test]
#[ignore = "release: cargo test --release --test plasticity -- --ignored"]
fn a_yielding_plate_closes_its_energy_balance_with_the_plastic_work() {
    let mut extra = PLASTIC.to_vec();
    extra.extend([
        "--set",
        "dynamics.end_time=0.1",
        "--set",
        "dynamics.frames=2",
    ]);
    let (o, _out, dir) = run_case("cases/oscillating_plate.toml", &extra);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = &read_json(&dir.join("summary.json"))["metrics"];
    let value = |key: &str| m[key].as_f64().unwrap_or_else(|| panic!("{key}"));
    let (initial, plastic) = (value("energy_initial"), value("energy_plastic_work"));
    // Measured at 0.1 s: drift 2.6e-6, 2.22 J of 4.06 J in plastic work, ε̄ᵖ up to 0.26.
    assert!(
        value("energy_drift_rel") < 1e-5,
        "{}",
        value("energy_drift_rel")
    );
    assert!(
        plastic > 0.5 * initial,
        "plastic work {plastic} of {initial}"
    );
    assert!(value("plastic_strain_max") > 0.2);
    let energy = std::fs::read_to_string(dir.join("energy.csv")).unwrap();
    assert!(energy
        .starts_with("step,time,kinetic,stored,external_work,dissipated,plastic_work,total\n"));
    let frame = std::fs::read_to_string(dir.join("oscillating_plate_0002.vtp")).unwrap();
    assert!(frame.contains("Name=\"plastic_strain\""));
}

#[test]
fn plasticity_does_not_depend_on_the_thread_count() {
    let out = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let dir = out.path().join(threads);
        let mut args = vec![
            "run",
            "cases/oscillating_plate.toml",
            "--out",
            dir.to_str().unwrap(),
            "--threads",
            threads,
            "-q",
            "--set",
            "dynamics.end_time=0.02",
            "--set",
            "dynamics.frames=2",
        ];
        args.extend(PLASTIC);
        let o = nodal(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        // Measured: ε̄ᵖ up to 0.059 by 0.02 s, so the returns are exercised.
        let strain = read_json(&dir.join("summary.json"))["metrics"]["plastic_strain_max"]
            .as_f64()
            .unwrap();
        assert!(strain > 0.05, "{strain}");
        outputs.push((
            std::fs::read(dir.join("oscillating_plate_0002.vtp")).unwrap(),
            std::fs::read(dir.join("energy.csv")).unwrap(),
        ));
    }
    assert!(
        outputs[0] == outputs[1],
        "outputs differ between 1 and 2 threads"
    );
}

/// `nodal check` on the plate with `sets`: exit 2, and the message names `key` and says `what`.
fn refused(sets: &[&str], key: &str, what: &str) {
    let mut args = vec!["check", "cases/oscillating_plate.toml", "-q"];
    args.extend(sets);
    let o = nodal(&args);
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{sets:?}: {message}");
    assert!(
        message.contains(key) && message.contains(what),
        "{sets:?}: {message}"
    );
}

#[test]
fn bad_plasticity_keys_are_refused_by_name() {
    refused(
        &["--set", "dynamics.plasticity={ yield_stress = 1.0e4 }"],
        "dynamics.plasticity",
        "hencky",
    );
    let hencky = ["--set", "dynamics.material=\"hencky\"", "--set"];
    for (plasticity, key, what) in [
        (
            "{ yield_stress = -1.0 }",
            "dynamics.plasticity.yield_stress",
            "-1",
        ),
        (
            "{ yield_stress = 1.0e4, hardening_modulus = -5.0 }",
            "dynamics.plasticity.hardening_modulus",
            "-5",
        ),
        (
            "{ yield_stress = 1.0e4, saturation_stress = 2.0e4 }",
            "dynamics.plasticity",
            "saturation_exponent",
        ),
        (
            "{ yield_stress = 1.0e4, saturation_stress = 5.0e3, saturation_exponent = 10.0 }",
            "dynamics.plasticity.saturation_stress",
            "yield_stress",
        ),
        ("{ yield = 1.0e4 }", "yield", "unknown"),
    ] {
        let set = format!("dynamics.plasticity={plasticity}");
        let mut sets = hencky.to_vec();
        sets.push(&set);
        refused(&sets, key, what);
    }
}

/// A run with J2 plasticity interrupted and restarted ends as the whole run, (a yield stress the plate passes before the cut), in the total
/// and the updated Lagrangian: the checkpoint carries each particle's committed plastic state.
#[cfg(unix)]
#[test]
#[ignore = "release: cargo test --release --test plasticity -- --ignored"]
fn an_interrupted_plastic_run_restarts_bit_for_bit() {
    let plastic = [
        "--set",
        "dynamics.material=\"hencky\"",
        "--set",
        "dynamics.plasticity={ yield_stress = 1.0e4, hardening_modulus = 1.0e5 }",
    ];
    restarts_bit_for_bit(&plastic);
    let mut updated = plastic.to_vec();
    updated.extend(UPDATED_LAGRANGIAN);
    restarts_bit_for_bit(&updated);
}

/// The width of the necking strip at each probe of the shipped case, `2 (x_ref + u_x) + h`
/// (the strip is symmetric about x = 0; `h` adds the half spacing outside each edge
/// particle), from the probe's reference position and its most negative `u_x`.
fn probe_width(m: &serde_json::Value, probe: &str, h: f64) -> f64 {
    let metric = |k: String| m[&k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"));
    2.0 * (metric(format!("probe_{probe}_position_x")) + metric(format!("probe_{probe}_min"))) + h
}

/// The plane-strain necking bar: the neck forms at the middle, where the imperfection is, and
/// the force passes a limit load. Reference: Considère's condition for a uniform strip in plane
/// strain with the case's saturation law, `(2/√3) σ_y'(ε̄) = σ_y(ε̄)`, gives 9.296 MN/m at
/// ε̄ = 0.132 (the imperfect middle section, 0.982 W, would carry 9.13). Measured: the width
/// falls monotonically toward the middle, to 0.711 W at the middle (symmetric about it to
/// 0.05 %); the force peaks at 9.345 MN/m (+0.5 %) and falls to 8.76 by the end (with the
/// one-sided hourglass misfit of earlier versions: 0.763 W, 9.416 MN/m, 9.16).
#[test]
#[ignore = "release: about 40 s (the necking bar)"]
fn the_necking_bar_necks_at_the_middle_past_consideres_limit_load() {
    let (_guard, dir) = common::run_shipped("cases/necking_bar_2d.toml");
    let s = read_json(&dir.join("summary.json"));
    let m = &s["metrics"];
    let h = m["spacing"].as_f64().unwrap();
    let width = |probe: &str| probe_width(m, probe, h);
    let (w0, middle) = (12.826e-3, width("middle"));
    for (near, far) in [("20", "8"), ("8", "4")] {
        for side in ["above", "below"] {
            let (a, b) = (
                width(&format!("{side}_{near}")),
                width(&format!("{side}_{far}")),
            );
            assert!(middle < a && a < b, "{side}: {middle} < {a} < {b} fails");
        }
        let (a, b) = (
            width(&format!("above_{near}")),
            width(&format!("below_{near}")),
        );
        assert!(
            (a / b - 1.0).abs() < 0.005,
            "not symmetric about the middle: {a}, {b}"
        );
    }
    assert!(
        middle / w0 < 0.85,
        "no neck: the middle is {} W",
        middle / w0
    );

    // The pulled end's force, as a moving mean over 1 % of the records (the elastic waves
    // ring about the quasi-static curve).
    let force = csv_column(&dir.join("reactions.csv"), "reaction_pulled_y");
    let window = (force.len() / 100).max(1);
    let mean: Vec<f64> = force
        .windows(window)
        .map(|w| w.iter().sum::<f64>() / window as f64)
        .collect();
    let peak = mean.iter().copied().fold(f64::MIN, f64::max);
    let last = *mean.last().unwrap();
    let considere = 9.296e6;
    assert!(
        (peak / considere - 1.0).abs() < 0.02,
        "limit load {peak} N/m against Considère's {considere}"
    );
    assert!(
        last < 0.99 * peak,
        "no limit load: {last} after the peak {peak}"
    );
    assert!(m["energy_drift_rel"].as_f64().unwrap() < 1e-8, "{m}");
}

/// The column `name` of the table at `path` (a header line, then comma-separated numbers).
fn csv_column(path: &std::path::Path, name: &str) -> Vec<f64> {
    let table = std::fs::read_to_string(path).unwrap();
    let mut lines = table.lines();
    let column = lines
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("{name} in {}", path.display()));
    lines
        .map(|l| l.split(',').nth(column).unwrap().parse().unwrap())
        .collect()
}

/// The Taylor bar's final length (the top of the axis, the face nodes staying at z = 0) and
/// face radius (the edge of the face on the plane y = 0), in metres, from the final
/// coordinates of their probes in `summary.json`.
fn taylor_length_and_radius(metric: impl Fn(&str) -> f64) -> (f64, f64) {
    (
        metric("probe_top_final_coordinate"),
        metric("probe_face_edge_final_coordinate"),
    )
}

/// Asserts what the Taylor bar must do whatever the spacing: the wall never crossed by 0.1 h,
/// the balance closed to 1 % with the plastic work and the wall counted, the impact energy
/// turned into plastic work; returns `(L, R, ε̄ᵖ max)` of the run in `dir`.
fn taylor_checks(dir: &std::path::Path) -> (f64, f64, f64) {
    let s = read_json(&dir.join("summary.json"));
    let m = &s["metrics"];
    let metric = |k: &str| m[k].as_f64().unwrap_or_else(|| panic!("{k} in {m}"));
    assert!(metric("wall_penetration_max") < 0.1, "{m}");
    assert!(metric("energy_drift_rel") < 0.01, "{m}");
    // Nearly all the impact energy ends as plastic work (a quarter of ½ m v²).
    let work = metric("energy_plastic_work") / metric("energy_initial");
    assert!(work > 0.95, "plastic work {work} of the impact energy");
    // A zero-energy mode at the face runs ε̄ᵖ away (to 45 with too weak a control): not a
    // comparison with DYNA3D's 3.24, a check that the mode stays bounded.
    let strain = metric("plastic_strain_max");
    assert!(strain < 6.0, "ε̄ᵖ max {strain}");
    let (length, radius) = taylor_length_and_radius(metric);
    (length, radius, strain)
}

/// The shipped Taylor bar (quarter model, h = 0.5 mm, 2943 particles, c_hg = 4). DYNA3D:
/// 21.66 mm, 7.02 mm, ε̄ᵖ 3.24. Measured: L = 21.03 mm (−2.9 %), R = 6.38 mm (−9.1 %), ε̄ᵖ 2.45,
/// the wall overlap 0.042 h, the balance to 1.5e-4. The bounds below hold that coarsest state;
/// the 2 % and 4 % are asserted at 0.25 mm by the refinement study below.
#[test]
#[ignore = "release: about 25 s (the Taylor bar, quarter model)"]
fn the_taylor_bar_flattens_on_its_quarter_model() {
    let (_guard, dir) = common::run_shipped("cases/taylor_bar_3d.toml");
    let (length, radius, strain) = taylor_checks(&dir);
    assert!((length / 21.66e-3 - 1.0).abs() < 0.035, "L = {length}");
    assert!((radius / 7.02e-3 - 1.0).abs() < 0.10, "R = {radius}");
    assert!(strain > 2.0, "ε̄ᵖ max {strain}");
}

/// The Taylor bar at h = 0.5, 0.35 and 0.25 mm (2943, 7726 and 19 128 particles in the quarter
/// model): the length and the face radius move toward DYNA3D's at every refinement, and at
/// 0.25 mm are within 2 % and 4 % of it (measured: 21.53 mm, −0.6 %; 7.02 mm, 0.0 %).
#[test]
#[ignore = "release: about 9 min (docs/development.md's full command; not in CI)"]
fn the_taylor_bar_refinement_moves_toward_the_reference() {
    let mut last: Option<(f64, f64)> = None;
    for h in [0.0005_f64, 0.00035, 0.00025] {
        let spacing = format!("cloud.spacing={h}");
        let wall = format!("walls[0].point=[0.0, 0.0, {}]", -0.5 * h);
        let (o, _out, dir) = run_case(
            "cases/taylor_bar_3d.toml",
            &["--set", &spacing, "--set", &wall],
        );
        assert!(o.status.success(), "h = {h}: {}", stderr(&o));
        let (length, radius, _) = taylor_checks(&dir);
        let (dl, dr) = ((length - 21.66e-3).abs(), (radius - 7.02e-3).abs());
        if h == 0.00025 {
            // The acceptance: 2 % and 4 % of DYNA3D at no more than 20 000 particles.
            let nodes = read_json(&dir.join("summary.json"))["nodes"]
                .as_f64()
                .unwrap();
            assert!(nodes <= 20_000.0, "{nodes} particles");
            assert!(
                dl < 0.02 * 21.66e-3 && dr < 0.04 * 7.02e-3,
                "L {length}, R {radius}"
            );
        }
        if let Some((before_l, before_r)) = last {
            assert!(
                dl < before_l && dr < before_r,
                "h = {h}: L {length}, R {radius}"
            );
        }
        last = Some((dl, dr));
    }
}
