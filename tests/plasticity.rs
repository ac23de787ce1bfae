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
