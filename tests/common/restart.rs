//! The restart check shared by the tests of restarts: a run interrupted by Ctrl-C after its
//! first frame and restarted ends exactly where the uninterrupted run ends, bit for bit.

use super::{nodal, read_json, stderr};

/// The overrides that run a total-Lagrangian case in the updated-Lagrangian formulation: no
/// reference correction (which it refuses) and the hourglass control it needs.
pub const UPDATED_LAGRANGIAN: &[&str] = &[
    "--set",
    "dynamics.formulation=\"updated_lagrangian\"",
    "--set",
    "operators.correction=\"none\"",
    "--set",
    "dynamics.hourglass=1.0",
];

/// Runs the oscillating plate (to 0.05 s, 5 frames, with `extra` options) whole, and cut by
/// SIGINT after its first frame then restarted; asserts that both end with the same bits.
pub fn restarts_bit_for_bit(extra: &[&str]) {
    case_restarts_bit_for_bit("cases/oscillating_plate.toml", extra);
}

/// Runs `case` (to 0.05 s, 5 frames, with `extra` options) whole, and cut by SIGINT after its
/// first frame then restarted; asserts that both end with the same bits: the series, the last
/// frame and every table the whole run wrote.
pub fn case_restarts_bit_for_bit(case: &str, extra: &[&str]) {
    let stem = std::path::Path::new(case)
        .file_stem()
        .unwrap()
        .to_string_lossy()
        .into_owned();
    let mut sets = vec![
        "--set",
        "dynamics.end_time=0.05",
        "--set",
        "dynamics.frames=5",
    ];
    sets.extend(extra);
    let out = tempfile::tempdir().unwrap();
    let whole = out.path().join("whole");
    let cut = out.path().join("cut");
    let mut args = vec!["run", case, "--out", whole.to_str().unwrap(), "-q"];
    args.extend(&sets);
    let o = nodal(&args);
    assert!(o.status.success(), "{}", stderr(&o));

    let child = std::process::Command::new(env!("CARGO_BIN_EXE_nodal"))
        .args(["run", case, "--out", cut.to_str().unwrap(), "-q"])
        .args(&sets)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let first_frame = cut.join(format!("{stem}_0001.vtp"));
    while !first_frame.exists() {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let status = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("--restart"), "{}", stderr(&o));
    assert!(!cut.join("summary.json").exists());
    assert!(cut.join("checkpoint.json").exists());

    let o = nodal(&["run", "--restart", cut.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let interruption_frames = std::fs::read_dir(&cut)
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            name.to_string_lossy().contains("_step")
        })
        .count();
    assert_eq!(interruption_frames, 0, "the interruption's frame stayed");
    let (series, last) = (format!("{stem}.pvd"), format!("{stem}_0005.vtp"));
    for file in [&series, &last, "energy.csv", "probes.csv", "reactions.csv"] {
        let Ok(a) = std::fs::read(whole.join(file)) else {
            assert!(
                !cut.join(file).exists(),
                "{file}: only the restarted run wrote it"
            );
            continue;
        };
        let b = std::fs::read(cut.join(file)).unwrap();
        assert!(a == b, "{file} differs after the restart");
    }
    let (a, b) = (
        read_json(&whole.join("summary.json")),
        read_json(&cut.join("summary.json")),
    );
    for key in [
        "steps",
        "end_time",
        "energy_drift_rel",
        "energy_dissipated",
        "probe_tip_max",
        "min_spacing_ratio",
    ] {
        assert_eq!(a["metrics"][key], b["metrics"][key], "metrics.{key}");
    }
}
