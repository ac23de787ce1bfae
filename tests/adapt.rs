//! `[adapt]` end to end: the adaptation of `cases/adapt_square.toml` lowers `‖∇*1‖_L2`, keeps
//! every node in the square, reports both defects, writes a cloud that `cloud.layout = "file"`
//! reads back as the same cloud; it runs before a diffusion study too; bad `[adapt]` keys exit
//! with status 2 naming the key and write nothing.

mod common;

use std::path::Path;

use common::{nodal, read_json, stderr};

const CASE: &str = "cases/adapt_square.toml";

/// Runs `case` into `dir` with `extra` options; its `summary.json`.
fn run(case: &str, dir: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["run", case, "--out", dir.to_str().unwrap(), "-q"];
    args.extend_from_slice(extra);
    let o = nodal(&args);
    assert!(o.status.success(), "{case}: {}", stderr(&o));
    read_json(&dir.join("summary.json"))
}

fn metric(summary: &serde_json::Value, key: &str) -> f64 {
    summary["metrics"][key]
        .as_f64()
        .unwrap_or_else(|| panic!("no metric {key}"))
}

/// The rows of a CSV file with a header, as numbers.
fn read_rows(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Every node of `adapted_cloud.csv` in the unit square: boundary nodes on an edge (to 1e-15:
/// the generator leaves some at `y = −4e-17`, which the box's signed distance rounds to 0, and
/// the read-back of the cloud checks `φ ≤ 0` with that distance), interior nodes at least
/// `margin · h` inside.
fn assert_inside_the_unit_square(path: &Path, h: f64, margin: f64) -> usize {
    let (header, rows) = read_rows(path);
    assert_eq!(header, ["x", "y", "boundary"]);
    for (i, r) in rows.iter().enumerate() {
        let depth = r[0].min(r[1]).min(1.0 - r[0]).min(1.0 - r[1]);
        if r[2] == 1.0 {
            assert!(
                (-1e-15..=1e-10 * h).contains(&depth),
                "boundary node {i}: {r:?}"
            );
        } else {
            assert!(depth >= margin * h, "interior node {i}: {r:?}");
        }
    }
    rows.len()
}

/// The case, made quick (h = 0.05, where the boundary layer bounds the reduction to about
/// 3×: 4.81 → 1.56, see docs/validation.md), on two threads and on one (the same cloud, bit for bit);
/// then the adapted cloud, read back without `[adapt]`, gives the same `compat_error_l2`.
#[test]
fn adaptation_lowers_the_defect_keeps_the_square_and_reads_back() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("adapted");
    let h = 0.05;
    let s = run(
        CASE,
        &dir,
        &[
            "--set",
            "cloud.spacing=0.05",
            "--set",
            "adapt.iterations=100",
        ],
    );
    let (initial, adapted) = (
        metric(&s, "compat_error_l2_initial"),
        metric(&s, "compat_error_l2"),
    );
    assert!(initial > 2.5 * adapted, "{initial} → {adapted}");
    assert_eq!(metric(&s, "adapt_compat_error_l2"), adapted);
    assert!(s["timings"]["adapt"].as_f64().is_some());
    let (header, history) = read_rows(&dir.join("adapt.csv"));
    assert_eq!(
        header,
        [
            "iteration",
            "compat_error_l2",
            "compat_error_max",
            "largest_move",
            "step"
        ]
    );
    assert_eq!(history.len() as f64, metric(&s, "adapt_iterations") + 1.0);
    assert_eq!(history[0][1], initial);
    assert_eq!(history[history.len() - 1][1], adapted);
    assert!(history.windows(2).all(|w| w[1][1] <= w[0][1]));
    assert!(history.iter().all(|r| r[3] <= 0.1 + 1e-12));
    let cloud = dir.join("adapted_cloud.csv");
    let nodes = assert_inside_the_unit_square(&cloud, h, 0.25);
    assert_eq!(nodes as f64, metric(&s, "nodes"));
    let serial = out.path().join("serial");
    let quick = [
        "--set",
        "cloud.spacing=0.05",
        "--set",
        "adapt.iterations=100",
    ];
    run(CASE, &serial, &[&quick[..], &["--threads", "1"]].concat());
    assert!(
        std::fs::read(serial.join("adapted_cloud.csv")).unwrap() == std::fs::read(&cloud).unwrap(),
        "the adapted cloud depends on the thread count"
    );

    let mut case: toml::Table = toml::from_str(&std::fs::read_to_string(CASE).unwrap()).unwrap();
    case.remove("adapt");
    let c = case["cloud"].as_table_mut().unwrap();
    c.insert("layout".into(), "file".into());
    c.insert("file".into(), cloud.to_str().unwrap().into());
    c.insert("spacing".into(), h.into());
    c.remove("jitter");
    let path = out.path().join("reread.toml");
    std::fs::write(&path, toml::to_string(&case).unwrap()).unwrap();
    let again = run(path.to_str().unwrap(), &out.path().join("reread"), &[]);
    assert_eq!(metric(&again, "compat_error_l2"), adapted);
    assert_eq!(metric(&again, "nodes"), metric(&s, "nodes"));
}

/// A diffusion study with uncorrected RSPH1 on Shepard volumes adapts every run's cloud
/// before solving: each run directory has its history and cloud, and reports both defects.
#[test]
fn a_diffusion_study_adapts_every_run() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("study");
    let s = run(
        "cases/poisson_square.toml",
        &dir,
        &[
            "--set",
            "study.spacings=[0.1, 0.05]",
            "--set",
            "operators.correction=none",
            "--set",
            "operators.volumes=shepard",
            "--set",
            "adapt.iterations=10",
        ],
    );
    for k in 0..2 {
        let run = read_json(&dir.join(format!("run_{k}/summary.json")));
        assert!(metric(&run, "compat_error_l2") < metric(&run, "compat_error_l2_initial"));
        assert!(metric(&run, "error_l2_rel").is_finite());
        assert!(dir.join(format!("run_{k}/adapt.csv")).exists());
        assert!(dir.join(format!("run_{k}/adapted_cloud.csv")).exists());
    }
    assert!(s["study"]["rate_error_l2_rel"].as_f64().is_some());
}

/// Each bad `[adapt]` key exits with status 2, names the key and writes nothing.
#[test]
fn bad_adapt_keys_exit_2_naming_the_key() {
    let cases: [(&[&str], &[&str]); 8] = [
        (&["--set", "adapt.step=0"], &["adapt.step", "0"]),
        (&["--set", "adapt.iterations=0"], &["adapt.iterations", "0"]),
        (&["--set", "adapt.target=-1.0"], &["adapt.target", "-1"]),
        (&["--set", "adapt.max_move=0.7"], &["adapt.max_move", "0.7"]),
        (&["--set", "adapt.margin=0.5"], &["adapt.margin", "0.5"]),
        (&["--set", "adapt.stepp=0.1"], &["stepp", "expected"]),
        (&["--set", "case.problem=cloud"], &["adapt", "\"cloud\""]),
        (
            &[
                "--set",
                "cloud.layout=lattice",
                "--set",
                "cloud.boundary=embedded",
                "--set",
                "cloud.grading=\"0.5\"",
            ],
            &["adapt", "cloud.grading"],
        ),
    ];
    for (extra, needles) in cases {
        let out = tempfile::tempdir().unwrap();
        let dir = out.path().join("never");
        let mut args = vec!["run", CASE, "--out", dir.to_str().unwrap(), "-q"];
        args.extend_from_slice(extra);
        let o = nodal(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(!dir.exists(), "{extra:?} wrote {}", dir.display());
        for n in needles {
            assert!(err.contains(n), "{extra:?}: {n:?} not in: {err}");
        }
    }
}

/// The case as it stands (h = 0.01, 10 201 nodes, 200 iterations): `‖∇*1‖_L2` falls at least
/// 10× (measured 24.82 → 1.58) and every node stays in the square.
#[test]
#[ignore = "10^4 nodes, 200 iterations: run in release"]
fn the_adapt_square_case_lowers_the_defect_tenfold() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("o");
    let s = run(CASE, &dir, &[]);
    let (initial, adapted) = (
        metric(&s, "compat_error_l2_initial"),
        metric(&s, "compat_error_l2"),
    );
    assert!(initial >= 10.0 * adapted, "{initial} → {adapted}");
    assert_inside_the_unit_square(&dir.join("adapted_cloud.csv"), 0.01, 0.25);
}

/// `[adapt]` before a dynamics run: the oscillating plate with uncorrected SPH starts from the
/// adapted cloud, whose reference operators have a smaller `‖∇*1‖_L2` than the lattice's
/// (measured 3.67 → 1.83 after 30 iterations); `compat_error_l2_initial` is the lattice's
/// figure, the one the same run without `[adapt]` reports, and the run keeps its energy.
#[test]
fn adaptation_before_dynamics_lowers_the_defect_of_uncorrected_sph() {
    let out = tempfile::tempdir().unwrap();
    let sph = [
        "--set",
        "operators.gradient=sph",
        "--set",
        "operators.correction=none",
        "--set",
        "dynamics.end_time=0.01",
        "--set",
        "dynamics.frames=1",
    ];
    let plain = run(
        "cases/oscillating_plate.toml",
        &out.path().join("plain"),
        &sph,
    );
    let mut adapted_args = sph.to_vec();
    adapted_args.extend(["--set", "adapt.iterations=30"]);
    let dir = out.path().join("adapted");
    let adapted = run("cases/oscillating_plate.toml", &dir, &adapted_args);
    let lattice = metric(&plain, "compat_error_l2");
    assert_eq!(metric(&adapted, "compat_error_l2_initial"), lattice);
    let after = metric(&adapted, "compat_error_l2");
    assert!(after < 0.6 * lattice, "{lattice} → {after}");
    assert_eq!(after, metric(&adapted, "adapt_compat_error_l2"));
    assert!(metric(&adapted, "energy_drift_rel") < 1e-4);
    assert!(dir.join("adapt.csv").is_file() && dir.join("adapted_cloud.csv").is_file());
}
