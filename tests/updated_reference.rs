//! The updated-reference formulation through the binary (issue 14): a free body at rest and in
//! rigid translation stays unstrained, in rigid rotation keeps its shape; results do not depend
//! on the thread count. (Its restart bit for bit is in `tests/dynamics.rs`; the stretched-bar family in
//! `crates/nodal-dynamics/tests/updated_reference.rs`.)

mod common;

use common::{nodal, run_summary, stderr};

const UPDATED_REFERENCE: &str = "dynamics.formulation=\"updated_reference\"";

/// The free disk of `cases/free_body_rest.toml` in the updated-reference formulation, with
/// `extra` overrides: its metrics.
fn free_disk(extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "--set",
        UPDATED_REFERENCE,
        "--set",
        "dynamics.uniform_pressure=0.0",
        "--set",
        "operators.correction=\"exact\"",
    ];
    args.extend(extra);
    run_summary("cases/free_body_rest.toml", &args)
}

#[test]
#[ignore = "validation: 10 s in release"]
fn a_free_body_keeps_its_shape_at_rest_and_in_rigid_motion() {
    let s = free_disk(&[]);
    let m = &s["metrics"];
    let h = s["spacing"].as_f64().unwrap();
    let moved =
        m["probe_edge_max"].as_f64().unwrap().abs() + m["probe_edge_min"].as_f64().unwrap().abs();
    assert!(moved < 1e-9 * h, "the edge moved by {moved}");
    assert!(m["energy_kinetic"].as_f64().unwrap() < 1e-20);
    // Rigid translation: no strain at all.
    let s = free_disk(&[
        "--set",
        r#"dynamics.initial_velocity={value=["1.0", "0.5"]}"#,
    ]);
    let m = &s["metrics"];
    let (stored, kinetic) = (
        m["energy_stored"].as_f64().unwrap(),
        m["energy_kinetic"].as_f64().unwrap(),
    );
    assert!(
        stored < 1e-9 * kinetic,
        "stored {stored}, kinetic {kinetic}"
    );
    // Rigid rotation at 10 rad/s (0.5 rad over the run): the explicit steps stretch the disk a
    // little and its elasticity answers with the centripetal force, so some energy is stored,
    // 2e-4 of the kinetic energy in the total Lagrangian. The Green strain ignores the
    // rotation, so with the default update strain the reference never moves and the run is the
    // total Lagrangian's but for the hourglass weights, which are the updated Lagrangian's.
    // Without the control the two are the same computation (measured: stored energies 2e-11
    // apart). With it (c_hg = 0.5) they differ by the weights only, and the end snapshot of the
    // disk's breathing, whose phase the weights shift, by 3.8 % in stored energy (0.5 % with the
    // one-sided misfit of earlier versions), which says nothing about either. With an update
    // strain of 5e-4 it moves several times, and the disk must answer as without the moves
    // (measured: stored energy 2e-5 from the run without moves, drift 6.9e-8).
    let rotation = r#"dynamics.initial_velocity={value=["-10.0*y", "10.0*x"]}"#;
    let without_control = ["--set", "dynamics.hourglass=0.0"];
    let total = run_summary(
        "cases/free_body_rest.toml",
        &[
            "--set",
            "dynamics.formulation=\"total_lagrangian\"",
            "--set",
            "dynamics.uniform_pressure=0.0",
            "--set",
            rotation,
            without_control[0],
            without_control[1],
        ],
    );
    let same = free_disk(&["--set", rotation, without_control[0], without_control[1]]);
    for (key, tolerance) in [
        ("energy_stored", 1e-8),
        ("energy_kinetic", 1e-8),
        ("min_spacing_ratio", 1e-8),
    ] {
        let (a, b) = (
            total["metrics"][key].as_f64().unwrap(),
            same["metrics"][key].as_f64().unwrap(),
        );
        assert!((a / b - 1.0).abs() < tolerance, "{key}: {a} against {b}");
    }
    let updated = free_disk(&["--set", rotation]);
    let moved = free_disk(&["--set", rotation, "--set", "dynamics.update_strain=5e-4"]);
    let m = &moved["metrics"];
    for key in ["energy_stored", "min_spacing_ratio"] {
        let (a, b) = (
            updated["metrics"][key].as_f64().unwrap(),
            m[key].as_f64().unwrap(),
        );
        assert!(
            (a / b - 1.0).abs() < 1e-3,
            "{key}: {a} without moves, {b} with"
        );
    }
    assert!(m["energy_drift_rel"].as_f64().unwrap() < 1e-6);
}

/// With an update strain of 0.01 the reference moves from the first steps (measured: the energy
/// table departs from a run without moves at its ninth row), so the moves are covered too.
#[test]
fn the_updated_reference_does_not_depend_on_the_thread_count() {
    let out = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let dir = out.path().join(threads);
        let o = nodal(&[
            "run",
            "cases/tension_bar_stabilised.toml",
            "--out",
            dir.to_str().unwrap(),
            "--threads",
            threads,
            "-q",
            "--set",
            UPDATED_REFERENCE,
            "--set",
            "dynamics.uniform_pressure=0.0",
            "--set",
            "dynamics.update_strain=0.01",
            "--set",
            "dynamics.end_time=0.02",
            "--set",
            "dynamics.frames=2",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        outputs.push((
            std::fs::read(dir.join("tension_bar_stabilised_0002.vtp")).unwrap(),
            std::fs::read(dir.join("energy.csv")).unwrap(),
            std::fs::read(dir.join("reactions.csv")).unwrap(),
        ));
    }
    assert!(
        outputs[0] == outputs[1],
        "outputs differ between 1 and 2 threads"
    );
}

#[test]
#[ignore = "validation: 3 s in release"]
fn a_plate_with_a_hole_stretched_to_half_again_its_length_holds() {
    // Measured: to the end in one piece, min_spacing_ratio 0.66, drift 3e-6 (its pair stretch
    // against finite elements is checked by .ci/run with tests/vtk/pair_stretch.py --fe). Before the
    // fix of the carried boundary vectors an update strain of 0.1 broke it above the hole at
    // 0.45 s (docs/validation.md).
    let s = run_summary("cases/plate_hole_stretched.toml", &[]);
    let m = &s["metrics"];
    assert!(m["end_time"].as_f64().unwrap() >= 0.6 - 1e-9);
    let spacing = m["min_spacing_ratio"].as_f64().unwrap();
    assert!(spacing >= 0.5, "{spacing}");
    let drift = m["energy_drift_rel"].as_f64().unwrap();
    assert!(drift <= 1e-4, "{drift}");
}

#[test]
#[ignore = "validation: 30 s in release"]
fn the_twisting_column_holds_with_its_references_moving() {
    // Measured: 5 updates, to 0.5 s, drift 4.3e-5, min_spacing_ratio 0.88 (the total
    // Lagrangian: 2.6e-5, 0.85). Without the fix of the carried boundary vectors to the
    // geometric precondition it inverted a particle at 0.246 s (docs/validation.md).
    let s = run_summary(
        "cases/twisting_column_3d.toml",
        &["--set", UPDATED_REFERENCE],
    );
    let m = &s["metrics"];
    assert!(m["end_time"].as_f64().unwrap() >= 0.5);
    let drift = m["energy_drift_rel"].as_f64().unwrap();
    assert!(drift <= 1e-4, "energy drift {drift}");
    let spacing = m["min_spacing_ratio"].as_f64().unwrap();
    assert!(spacing >= 0.5, "smallest neighbour distance {spacing} h");
    assert!(m["probe_top_min"].as_f64().unwrap() < -0.5);
    let updates = m["reference_updates"].as_f64().unwrap();
    assert!(updates >= 3.0, "the references moved {updates} times");
}
