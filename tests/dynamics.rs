//! End-to-end tests of problem `"dynamics"` through the binary: the case files against the
//! library's reference problems, the tension bar, the rubber rings and the column (release,
//! ignored by default: `cargo test --release --test dynamics -- --ignored`), thread-count
//! determinism, restarts, runs that go wrong, and bad input. The plate's validations run
//! through the library (`crates/nodal-dynamics/tests/plate.rs`).

mod common;

#[cfg(unix)]
use common::restart::{case_restarts_bit_for_bit, restarts_bit_for_bit, UPDATED_LAGRANGIAN};
use common::{nodal, read_json, run_case, run_summary, stderr};

/// The plate's validations (thin-plate period, SPHinXsys) run through the library, on
/// `nodal_dynamics::reference::OscillatingPlate` (`crates/nodal-dynamics/tests/plate.rs`); this
/// shows that the case files are that same problem: the same figures, bit for bit.
#[test]
fn the_plate_cases_are_the_library_reference_plate() {
    use nodal::dynamics::reference::OscillatingPlate;
    use nodal::dynamics::Quiet;
    let end_time = 0.01;
    for (case, wave_fraction) in [
        ("cases/oscillating_plate.toml", 0.05),
        ("cases/oscillating_plate_linear.toml", 0.001),
    ] {
        let s = run_summary(case, &["--set", "dynamics.end_time=0.01"]);
        let m = &s["metrics"];
        let plate = OscillatingPlate {
            wave_fraction,
            ..OscillatingPlate::default()
        };
        let (cloud, disc, kernel) = plate.discretise().unwrap();
        let mut run = plate
            .problem(&cloud, end_time)
            .start(&cloud, disc.clone(), &kernel)
            .unwrap();
        run.run_until(end_time, &mut Quiet).unwrap();
        let report = run.report();
        assert_eq!(m["steps"].as_f64(), Some(report.steps as f64), "{case}");
        assert_eq!(
            m["probe_tip_max"].as_f64(),
            Some(report.probes[0].max),
            "{case}"
        );
        assert_eq!(
            m["energy_kinetic"].as_f64(),
            Some(report.energies.kinetic),
            "{case}"
        );
        assert_eq!(
            m["reaction_clamp_y"].as_f64(),
            Some(report.reactions[0].1[1]),
            "{case}"
        );
    }
}

#[test]
fn dynamics_does_not_depend_on_the_thread_count() {
    // Both formulations: the total-Lagrangian plate, and the updated-Lagrangian bar with its
    // hourglass control, uniform pressure and neighbour updates (the pulled end moves 10 mm,
    // several times half the skin).
    for (case, name, end_time, header) in [
        (
            "cases/oscillating_plate.toml",
            "oscillating_plate",
            "0.004",
            "time,reaction_clamp_x,reaction_clamp_y\n",
        ),
        (
            "cases/tension_bar_stabilised.toml",
            "tension_bar_stabilised",
            "0.02",
            "time,reaction_held_x,reaction_held_y,reaction_pulled_x,reaction_pulled_y\n",
        ),
    ] {
        let out = tempfile::tempdir().unwrap();
        let mut outputs = Vec::new();
        for threads in ["1", "2"] {
            let dir = out.path().join(threads);
            let o = nodal(&[
                "run",
                case,
                "--out",
                dir.to_str().unwrap(),
                "--threads",
                threads,
                "-q",
                "--set",
                &format!("dynamics.end_time={end_time}"),
                "--set",
                "dynamics.frames=2",
            ]);
            assert!(o.status.success(), "{case}: {}", stderr(&o));
            outputs.push((
                std::fs::read(dir.join(format!("{name}_0002.vtp"))).unwrap(),
                std::fs::read(dir.join("energy.csv")).unwrap(),
                std::fs::read(dir.join("probes.csv")).ok(),
                std::fs::read_to_string(dir.join("reactions.csv")).ok(),
            ));
        }
        assert!(
            outputs[0] == outputs[1],
            "{case}: outputs differ between 1 and 2 threads"
        );
        let reactions = outputs[0].3.as_deref().unwrap_or_default();
        assert!(
            reactions.starts_with(header),
            "{case}: reactions.csv header"
        );
        assert!(reactions.lines().count() > 10, "{case}: reactions.csv rows");
    }
}

#[test]
fn an_unstable_run_stops_with_a_diagnosis_and_keeps_its_output() {
    let (o, _out, dir) = run_case(
        "cases/oscillating_plate.toml",
        &[
            "--set",
            "dynamics.time_step=2e-4",
            "--set",
            "dynamics.end_time=0.2",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let message = stderr(&o);
    assert!(message.contains("particle"), "{message}");
    assert!(message.contains("last good frame"), "{message}");
    assert!(dir.join("oscillating_plate_0000.vtp").exists());
    assert!(dir.join("oscillating_plate.pvd").exists());
    assert!(dir.join("energy.csv").exists());
    assert!(!dir.join("summary.json").exists());
}

#[test]
fn reduced_plate_run_reports_the_metrics_of_the_issue() {
    let s = run_summary(
        "cases/oscillating_plate.toml",
        &[
            "--set",
            "dynamics.end_time=0.01",
            "--set",
            r#"probes=[{name="tip", position=[0.2, 0.0], component="y"}, {name="root", position=[-0.03, 0.0], component="y"}]"#,
        ],
    );
    let m = &s["metrics"];
    for key in [
        "steps",
        "end_time",
        "energy_drift_rel",
        "min_spacing_ratio",
        "particle_steps_per_second",
        "wall_seconds",
        "probe_tip_max",
        "probe_tip_min",
    ] {
        assert!(m[key].as_f64().is_some(), "metrics.{key}");
    }
    assert!(m["end_time"].as_f64().unwrap() >= 0.01);
    // The clamp holds: a particle inside it never moves, while the tip does.
    assert_eq!(m["probe_root_max"].as_f64(), Some(0.0));
    assert_eq!(m["probe_root_min"].as_f64(), Some(0.0));
    assert!(m["probe_tip_max"].as_f64().unwrap() > 1e-3);
}

#[test]
fn bad_dynamics_input_is_named() {
    for (set, key) in [
        ("dynamics.cfl=1.5", "dynamics.cfl"),
        ("dynamics.uniform_pressure=1e5", "dynamics.uniform_pressure"),
        (
            "dynamics.contact={distance=0.0}",
            "dynamics.contact.distance",
        ),
        ("dynamics.end_time=-1.0", "dynamics.end_time"),
        (
            "probes=[{name=\"tip\", position=[0.2, 0.0], component=\"w\"}]",
            "probes[0].component",
        ),
        (
            "boundary_conditions=[{region=\"clamp\", type=\"displacement\", value=0.0}]",
            "boundary_conditions[0].type",
        ),
        (
            "boundary_conditions=[{region=\"clamp\", type=\"velocity\", value=\"2*x\"}]",
            "boundary_conditions[0].value",
        ),
        (
            "boundary_conditions=[{region=\"clamp\", type=\"velocity\", value=[\"0.5*min(t/0.05\", 0.0]}]",
            "boundary_conditions[0].value",
        ),
        (
            "dynamics.initial_velocity.length=0.0",
            "dynamics.initial_velocity.length",
        ),
        ("dynamics.poisson=0.5", "dynamics.poisson"),
        (
            "dynamics.artificial_viscosity={alpha=-1.0}",
            "dynamics.artificial_viscosity.alpha",
        ),
        ("study.spacings=[0.004, 0.002]", "study"),
        // A probe far outside the plate would follow its nearest particle silently.
        (
            "probes=[{name=\"far\", position=[5.0, 5.0], component=\"y\"}]",
            "probes[0].position",
        ),
    ] {
        let (o, _out, dir) = run_case(
            "cases/oscillating_plate.toml",
            &[
                "--set",
                set,
            ],
        );
        assert_eq!(o.status.code(), Some(2), "{set}: {}", stderr(&o));
        assert!(stderr(&o).contains(key), "{set}: {}", stderr(&o));
        assert!(!dir.exists(), "{set}: wrote output");
    }
}

#[test]
fn the_summary_of_a_dynamics_run_is_complete() {
    let (o, _out, dir) = run_case(
        "cases/oscillating_plate_linear.toml",
        &["--set", "dynamics.end_time=0.002"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let s = read_json(&dir.join("summary.json"));
    assert_eq!(s["problem"].as_str(), Some("dynamics"));
    let header = std::fs::read_to_string(dir.join("probes.csv")).unwrap();
    assert!(
        header.starts_with(
            "time,tip_ux,tip_uy,tip_vx,tip_vy,tip_stress_xx,tip_stress_yy,tip_stress_zz,\
             tip_stress_xy,tip_von_mises,tip_jacobian\n"
        ),
        "{header}"
    );
    let energy = std::fs::read_to_string(dir.join("energy.csv")).unwrap();
    assert!(energy
        .starts_with("step,time,kinetic,stored,external_work,dissipated,plastic_work,total\n"));
}

#[test]
#[ignore = "validation: 35 s in release"]
fn twisting_column_runs_stably_to_half_a_second() {
    // docs/validation.md: runs stably to 0.5 s without hourglass or tension instability, energy
    // conserved. Measured: drift 2.6e-5, smallest neighbour distance 0.85 h (0.79 h without the
    // hourglass control).
    let s = run_summary("cases/twisting_column_3d.toml", &[]);
    let m = &s["metrics"];
    assert!(m["end_time"].as_f64().unwrap() >= 0.5);
    let drift = m["energy_drift_rel"].as_f64().unwrap();
    assert!(drift <= 0.02, "energy drift {drift}");
    let spacing = m["min_spacing_ratio"].as_f64().unwrap();
    assert!(spacing >= 0.5, "smallest neighbour distance {spacing} h");
    // The top really twists: its corner moves by more than its half-width.
    assert!(m["probe_top_min"].as_f64().unwrap() < -0.5);
}

/// Ctrl-C finishes the step, writes a frame and a checkpoint and exits with status 130;
/// `nodal run --restart DIR` then ends exactly where the uninterrupted run ends, bit for bit.
#[cfg(unix)]
#[test]
fn an_interrupted_run_restarts_bit_for_bit() {
    restarts_bit_for_bit(&[]);
}

/// The same in the updated-Lagrangian formulation, whose checkpoint carries `F_i` and the
/// `F_i` of the step before (the volumes of the last gradient), with its hourglass control.
#[cfg(unix)]
#[test]
fn an_interrupted_updated_lagrangian_run_restarts_bit_for_bit() {
    restarts_bit_for_bit(UPDATED_LAGRANGIAN);
}

/// The same in the updated-reference formulation with a low update strain (0.01: the first
/// updates come a third of the way to the cut at the first frame), so that the reference moves
/// before and after the interruption: its checkpoint carries the
/// last reference positions and `F^r`, from which the stencils are rebuilt as at the update.
#[cfg(unix)]
#[test]
fn an_interrupted_updated_reference_run_restarts_bit_for_bit() {
    restarts_bit_for_bit(&[
        "--set",
        "dynamics.formulation=\"updated_reference\"",
        "--set",
        "dynamics.update_strain=0.01",
    ]);
}

/// The same with the artificial viscosity, whose forces (computed with half-step velocities)
/// the checkpoint carries.
#[cfg(unix)]
#[test]
fn an_interrupted_run_with_artificial_viscosity_restarts_bit_for_bit() {
    restarts_bit_for_bit(&[
        "--set",
        "dynamics.artificial_viscosity={ alpha = 1.0, beta = 2.0 }",
    ]);
}

/// The same for a block held by friction on a slope (`tan θ = 0.3 < μ_f = 0.5`): the friction
/// forces, computed with the half-step velocities and capped by the step, are what holds it, and
/// the checkpoint carries them.
#[cfg(unix)]
#[test]
fn an_interrupted_run_held_by_friction_restarts_bit_for_bit() {
    case_restarts_bit_for_bit(
        "cases/block_on_rough_floor.toml",
        &[
            "--set",
            "dynamics.gravity=[2.818882757405849, -9.396275858019496]",
            "--set",
            "dynamics.initial_velocity={ value = [\"0\", \"0\"] }",
        ],
    );
}

/// The same with a velocity that ramps up in time, prescribed on the clamp.
#[cfg(unix)]
#[test]
fn an_interrupted_run_with_a_ramped_velocity_restarts_bit_for_bit() {
    restarts_bit_for_bit(&[
        "--set",
        r#"boundary_conditions=[{region="clamp", type="velocity", value=["0.5*min(t/0.02, 1)", 0.0]}]"#,
    ]);
}

/// A checkpoint without the viscous forces (an older nodal's, or a run that had no viscosity)
/// restarts a run with viscosity, and says it cannot be bit for bit.
#[test]
fn a_restart_without_saved_viscous_forces_warns() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().to_str().unwrap();
    let o = nodal(&[
        "run",
        "cases/oscillating_plate.toml",
        "--out",
        dir,
        "-q",
        "--set",
        "dynamics.end_time=0.002",
        "--set",
        "dynamics.artificial_viscosity={ alpha = 1.0, beta = 2.0 }",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let path = out.path().join("checkpoint.json");
    let mut checkpoint = read_json(&path);
    let saved = checkpoint
        .as_object_mut()
        .unwrap()
        .remove("viscous_forces")
        .unwrap();
    assert!(!saved.as_array().unwrap().is_empty());
    std::fs::write(&path, checkpoint.to_string()).unwrap();
    let o = nodal(&["run", "--restart", dir]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("holds no artificial-viscosity forces"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn restart_needs_a_checkpoint() {
    let out = tempfile::tempdir().unwrap();
    let o = nodal(&["run", "--restart", out.path().to_str().unwrap(), "-q"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("case.resolved.toml"), "{}", stderr(&o));
}

#[test]
#[ignore = "validation: 40 s in release"]
fn updated_lagrangian_plate_with_hourglass_control_is_stable() {
    // Without hourglass control the large-amplitude plate blows up at 0.155 s in the
    // updated-Lagrangian formulation; with c_hg = 1 it runs (measured to 0.6 s: period 0.266 s,
    // tip peak 0.110, energy drift 1.6 %, smallest neighbour distance 0.90 h). SPHinXsys: tip
    // peak ≈ 0.113 (docs/validation.md).
    let s = run_summary(
        "cases/oscillating_plate.toml",
        &[UPDATED_LAGRANGIAN, &["--set", "dynamics.end_time=0.3"]].concat(),
    );
    let m = &s["metrics"];
    assert!(m["end_time"].as_f64().unwrap() >= 0.3);
    let peak = m["probe_tip_max"].as_f64().unwrap();
    assert!((peak / 0.113 - 1.0).abs() <= 0.1, "tip peak {peak}");
    let spacing = m["min_spacing_ratio"].as_f64().unwrap();
    assert!(spacing >= 0.5, "smallest neighbour distance {spacing} h");
    let drift = m["energy_drift_rel"].as_f64().unwrap();
    assert!(drift <= 0.02, "energy drift {drift}");
}

#[test]
#[ignore = "validation: 6 s in release"]
fn a_free_body_with_the_uniform_pressure_stays_at_rest() {
    let s = run_summary("cases/free_body_rest.toml", &[]);
    let m = &s["metrics"];
    let h = s["spacing"].as_f64().unwrap();
    let moved =
        m["probe_edge_max"].as_f64().unwrap().abs() + m["probe_edge_min"].as_f64().unwrap().abs();
    assert!(moved < 1e-3 * h, "the edge moved by {moved}");
    assert!(m["energy_kinetic"].as_f64().unwrap() < 1e-12);
    // At rest the design makes the body force-free; in rigid translation the cloud moves and
    // the pressure must still cancel: no strain (measured 4e-12 of the kinetic energy 19.6) and
    // no change of spacing.
    let s = run_summary(
        "cases/free_body_rest.toml",
        &[
            "--set",
            r#"dynamics.initial_velocity={value=["1.0", "0.5"]}"#,
        ],
    );
    let m = &s["metrics"];
    let (stored, kinetic) = (
        m["energy_stored"].as_f64().unwrap(),
        m["energy_kinetic"].as_f64().unwrap(),
    );
    assert!(
        stored < 1e-9 * kinetic,
        "stored {stored}, kinetic {kinetic}"
    );
    assert!((m["min_spacing_ratio"].as_f64().unwrap() - 1.0).abs() < 1e-5);
}

#[test]
#[ignore = "validation: 4 s in release"]
fn a_prescribed_stress_is_carried_to_the_held_end() {
    // Dynamic relaxation of the bar under σ_xx = 1e4 on its pulled end (total Lagrangian): at
    // rest the held end reacts −σ_xx H = −1000. Measured −1010.1: the boundary terms sit on the
    // end particles, h/2 inside the faces, and the fix of the geometric precondition
    // (Σ_j Γ_j ⊗ x_j = V I) scales them by 1 / (1 − h/L) = 1/0.99.
    let s = run_summary(
        "cases/tension_bar.toml",
        &[
            "--set",
            "dynamics.formulation=\"total_lagrangian\"",
            "--set",
            "operators.correction=\"exact\"",
            "--set",
            r#"boundary_conditions=[{region="held", type="velocity", value=[0.0, "free"]}, {region="pulled", type="stress", value=[1e4, 0.0, 0.0]}]"#,
            "--set",
            "dynamics.damping=100.0",
            "--set",
            "dynamics.end_time=0.5",
        ],
    );
    let m = &s["metrics"];
    let reaction = m["reaction_held_x"].as_f64().unwrap();
    assert!(
        (reaction / -1000.0 - 1.0 / 0.99).abs() < 1e-3,
        "reaction {reaction}"
    );
    assert!(m["energy_kinetic"].as_f64().unwrap() < 1e-10, "not at rest");
}

#[test]
#[ignore = "validation: 10 s in release"]
fn rubber_rings_bounce_and_separate_without_fragmenting() {
    // docs/validation.md (Gray et al. 2001): the rings meet, bounce and separate; energy within 5 %.
    let s = run_summary("cases/rubber_rings.toml", &[]);
    let m = &s["metrics"];
    assert_eq!(m["bodies"].as_f64(), Some(2.0));
    // The left ring started at +238 along x, the right one at −238: both reversed.
    assert!(m["body_0_velocity_x"].as_f64().unwrap() < -50.0);
    assert!(m["body_1_velocity_x"].as_f64().unwrap() > 50.0);
    // Apart by more than the contact distance (h), and each ring in one piece.
    assert!(m["body_gap_ratio"].as_f64().unwrap() > 1.0);
    assert!(m["min_spacing_ratio"].as_f64().unwrap() >= 0.5);
    let drift = m["energy_drift_rel"].as_f64().unwrap();
    assert!(drift <= 0.05, "energy drift {drift}");
}

#[test]
fn the_updated_lagrangian_formulation_takes_sph_or_rsph1() {
    let (o, _out, dir) = run_case(
        "cases/tension_bar.toml",
        &["--set", "operators.gradient=mls"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("operators.gradient"), "{}", stderr(&o));
    assert!(!dir.exists());
}

/// The updated reference rebuilds corrected RSPH1 at each update: another gradient would hold
/// only until the first one, so it is refused (MLS2 for thin bodies, MLS1 alike).
#[test]
fn the_updated_reference_takes_rsph1_only() {
    for gradient in ["mls2", "mls"] {
        let (o, _out, dir) = run_case(
            "cases/plate_hole_stretched.toml",
            &["--set", &format!("operators.gradient={gradient}")],
        );
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let said = stderr(&o);
        assert!(
            said.contains("operators.gradient") && said.contains(gradient),
            "{said}"
        );
        assert!(!dir.exists());
    }
}

#[test]
fn the_updated_lagrangian_formulation_refuses_a_reference_correction() {
    // It rebuilds its gradient on the current positions: a correction of the reference one would
    // be computed and thrown away (it used to be silently switched off).
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("o");
    for correction in ["exact", "approximate"] {
        let o = nodal(&[
            "check",
            "cases/tension_bar_stabilised.toml",
            "--set",
            &format!("operators.correction={correction:?}"),
        ]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let message = stderr(&o);
        assert!(message.contains("operators.correction"), "{message}");
        assert!(message.contains(correction), "{message}");
    }
    let o = nodal(&[
        "run",
        "cases/tension_bar_stabilised.toml",
        "--out",
        dir.to_str().unwrap(),
        "-q",
        "--set",
        "operators.correction=\"none\"",
        "--set",
        "dynamics.end_time=1e-4",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}
