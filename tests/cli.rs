//! The `nodal` binary end to end: every case runs and checks, bad input gets exit status 2 with
//! a message naming the key, and nothing is written on failure.

mod common;

use std::path::{Path, PathBuf};

use common::{nodal, read_json, run_case, run_summary, run_text, stderr};

fn cases() -> Vec<PathBuf> {
    let mut cases: Vec<PathBuf> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("cases"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .collect();
    cases.sort();
    cases
}

/// Number of points declared in a `.vtp` frame.
fn vtp_points(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    let at = text
        .find("NumberOfPoints=\"")
        .expect("a Piece with NumberOfPoints")
        + 16;
    text[at..].split('"').next().unwrap().parse().unwrap()
}

#[test]
fn check_accepts_every_case_and_writes_nothing() {
    let cases = cases();
    assert!(cases.len() >= 3);
    for case in cases {
        let out = tempfile::tempdir().unwrap();
        let target = out.path().join("never");
        let o = nodal(&[
            "check",
            case.to_str().unwrap(),
            "--out",
            target.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}: {}", case.display(), stderr(&o));
        assert!(!target.exists(), "check wrote {}", target.display());
    }
}

/// Overrides that make a case quick: a study reduced to its coarsest spacing, an adaptation to
/// two iterations, a dynamics run to its first few hundred steps. The full cases run in release in `.ci/run` and in the
/// validation tests; here every case only has to run.
fn reduced(case: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(case).unwrap();
    let table: toml::Table = toml::from_str(&text).unwrap();
    let mut sets = Vec::new();
    if let Some(spacings) = table
        .get("study")
        .and_then(|s| s.get("spacings"))
        .and_then(|s| s.as_array())
    {
        let coarsest = spacings
            .iter()
            .filter_map(|v| v.as_float())
            .fold(0.0, f64::max);
        sets.push(format!("study.spacings=[{coarsest}]"));
    }
    if table.contains_key("adapt") {
        sets.push("adapt.iterations=2".into());
    }
    if let Some(end) = table
        .get("dynamics")
        .and_then(|d| d.get("end_time"))
        .and_then(|t| t.as_float())
    {
        sets.push(format!("dynamics.end_time={}", end / 500.0));
    }
    sets
}

#[test]
fn every_case_runs_and_its_frames_match_the_summary() {
    for case in cases() {
        let out = tempfile::tempdir().unwrap();
        let dir = out.path().join("o");
        let mut args = vec![
            "run".to_string(),
            case.to_str().unwrap().to_string(),
            "--out".to_string(),
            dir.to_str().unwrap().to_string(),
            "-q".to_string(),
        ];
        for set in reduced(&case) {
            args.extend(["--set".to_string(), set]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = nodal(&args);
        assert!(o.status.success(), "{}: {}", case.display(), stderr(&o));
        let summary = read_json(&dir.join("summary.json"));
        let name = summary["case"].as_str().unwrap();
        let nodes = summary["nodes"].as_u64().unwrap() as usize;
        assert_eq!(
            summary["metrics"]["nodes"].as_f64().unwrap() as usize,
            nodes
        );
        let pvd = std::fs::read_to_string(dir.join(format!("{name}.pvd"))).unwrap();
        let frame = pvd
            .split("file=\"")
            .last()
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        assert_eq!(vtp_points(&dir.join(frame)), nodes, "{}", case.display());
        assert!(dir.join("case.resolved.toml").exists());
        for key in ["geometry", "cloud", "neighbours", "output", "total"] {
            assert!(summary["timings"][key].as_f64().is_some(), "timings.{key}");
        }
    }
}

#[test]
fn overrides_reach_the_run_and_the_resolved_case() {
    let (o, _out, dir) = run_case(
        "cases/cloud_square.toml",
        &[
            "--set",
            "cloud.spacing=0.05",
            "--set",
            "operators.kernel=cubic_spline",
            "--set",
            "cloud.layout=\"lattice\"",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = read_json(&dir.join("summary.json"));
    // Fitted vertex lattice of the unit square at h = 0.05: 21 × 21 nodes.
    assert_eq!(summary["nodes"].as_u64(), Some(441));
    assert_eq!(summary["spacing"].as_f64(), Some(0.05));
    let resolved: toml::Table =
        toml::from_str(&std::fs::read_to_string(dir.join("case.resolved.toml")).unwrap()).unwrap();
    assert_eq!(resolved["cloud"]["spacing"].as_float(), Some(0.05));
    assert_eq!(
        resolved["operators"]["kernel"].as_str(),
        Some("cubic_spline")
    );
    assert_eq!(resolved["cloud"]["layout"].as_str(), Some("lattice"));
}

#[test]
fn a_study_reports_runs_and_rates() {
    let (o, _out, dir) = run_case(
        "cases/cloud_disk_embedded.toml",
        &["--set", "study.spacings=[0.04, 0.02, 0.01]"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = read_json(&dir.join("summary.json"));
    let study = &summary["study"];
    assert_eq!(study["spacings"].as_array().unwrap().len(), 3);
    assert_eq!(study["nodes"].as_array().unwrap().len(), 3);
    // Nodes of a 2D domain grow like h^-2.
    let rate = study["rate_nodes"].as_f64().unwrap();
    assert!((rate + 2.0).abs() < 0.05, "rate_nodes = {rate}");
    for k in 0..3 {
        let run = read_json(&dir.join(format!("run_{k}/summary.json")));
        assert_eq!(run["nodes"].as_f64(), study["nodes"][k].as_f64());
    }
    assert_eq!(summary["nodes"].as_f64(), study["nodes"][2].as_f64());
}

/// Runs `check` on `case_text` and returns (exit code, stderr).
fn check_text(case_text: &str, extra: &[&str]) -> (i32, String) {
    let (o, _out, dir) = run_text(case_text, extra);
    assert!(!dir.exists(), "a failed run wrote {}", dir.display());
    (o.status.code().unwrap_or(-1), stderr(&o))
}

const SQUARE: &str = r#"
[case]
name = "bad"
problem = "cloud"
dimension = 2
[domain]
shape = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
[cloud]
spacing = 0.1
layout = "jittered"
jitter = 0.2
"#;

#[test]
fn bad_input_exits_2_naming_the_key() {
    let cases: Vec<(String, Vec<&str>, Vec<&str>)> = vec![
        (SQUARE.replace("spacing = 0.1", "spacing = 0.1\nspasing = 1"), vec![], vec!["spasing", "line", "expected"]),
        (SQUARE.replace("dimension = 2", "dimension = \"two\""), vec![], vec!["dimension"]),
        (SQUARE.replace("dimension = 2", "dimension = 4"), vec![], vec!["case.dimension", "4"]),
        (SQUARE.replace("spacing = 0.1", "spacing = -0.1"), vec![], vec!["cloud.spacing", "-0.1"]),
        (SQUARE.replace("spacing = 0.1", "spacing = 0"), vec![], vec!["cloud.spacing"]),
        (SQUARE.replace("spacing = 0.1", "spacing = 2.0"), vec![], vec!["cloud.spacing", "2"]),
        (SQUARE.replace("jitter = 0.2", "jitter = 0.5"), vec![], vec!["cloud.jitter", "0.5"]),
        (SQUARE.to_string(), vec!["--set", "operators.support=1.0"], vec!["operators.support", "1"]),
        (SQUARE.to_string(), vec!["--set", "operators.kernel=gauss"], vec!["kernel", "gauss", "wendland_c2"]),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=hexagonal"], vec!["layout", "hexagonal"]),
        (SQUARE.to_string(), vec!["--set", "case.problem=\"dynamics\""], vec!["dynamics", "is required by problem"]),
        (SQUARE.to_string(), vec!["--set", "domain.min=[0.0, 0.0, 0.0]"], vec!["domain.min", "3"]),
        (SQUARE.to_string(), vec!["--set", "domain.max=[-1.0, 1.0]"], vec!["domain"]),
        (SQUARE.to_string(), vec!["--max-nodes", "50"], vec!["--max-nodes", "50"]),
        (SQUARE.to_string(), vec!["--set", "study.spacings=[]"], vec!["study.spacings"]),
        (SQUARE.to_string(), vec!["--set", "study.spacings=[0.1]", "--set", "cloud.spacing=nan"], vec!["cloud.spacing", "NaN"]),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=file"], vec!["cloud.file"]),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=file", "--set", "cloud.file=nowhere.csv"], vec!["nowhere.csv"]),
        (
            SQUARE.replace("[domain]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]", "[domain]\nshape = \"disk\"\ncentre = [0.0, 0.0]\nradius = 0.01"),
            vec![],
            vec!["cloud.spacing"],
        ),
        (
            format!("{SQUARE}\n[regions.far]\nshape = \"disk\"\ncentre = [5.0, 5.0]\nradius = 0.5\n"),
            vec![],
            vec!["regions.far", "selects no node"],
        ),
        (
            SQUARE.replace("[domain]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]", "[domain]\nshape = \"half_space\"\npoint = [0.0, 0.0]\nnormal = [1.0, 0.0]"),
            vec![],
            vec!["domain", "unbounded"],
        ),
        (
            SQUARE.replace("[domain]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]", "[domain]\nshape = \"difference\"\nbase = { shape = \"box\", min = [0.0, 0.0], max = [1.0, 1.0] }\nminus = [{ shape = \"box\", min = [-1.0, -1.0], max = [2.0, 2.0] }]"),
            vec![],
            vec!["domain", "empty"],
        ),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=lattice", "--set", "cloud.grading=\"1 +\""], vec!["cloud.grading", "1 +"]),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=lattice", "--set", "cloud.grading=\"1 + t\""], vec!["cloud.grading", "t"]),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=lattice", "--set", "cloud.grading=\"x - 0.5\""], vec!["cloud.grading", "positive"]),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=lattice", "--set", "cloud.grading=\"1e-9\""], vec!["cloud.grading", "--max-nodes"]),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=lattice", "--set", "cloud.grading=\"min(1, 1e-9 + 10*(x - 0.5)^2)\""], vec!["cloud.grading", "h/2^10"]),
        (SQUARE.to_string(), vec!["--set", "cloud.grading=\"0.5\""], vec!["cloud.grading", "lattice"]),
        (SQUARE.to_string(), vec!["--set", "cloud.layout=lattice", "--set", "cloud.boundary=fitted", "--set", "cloud.grading=\"0.5\""], vec!["cloud.grading", "embedded"]),
        (SQUARE.replace("[case]", "[case]\n[case]"), vec![], vec!["line"]),
        (SQUARE.to_string(), vec!["--set", "nokey"], vec!["KEY=VALUE"]),
        (SQUARE.to_string(), vec!["--set", "operators.integration_cells=0"], vec!["operators.integration_cells", "0"]),
        (SQUARE.to_string(), vec!["--set", "operators.integration_order=40"], vec!["operators.integration_order", "40"]),
        (SQUARE.to_string(), vec!["--set", "operators.gradient=volume", "--set", "operators.correction=exact"], vec!["operators.correction", "compatible by construction"]),
        (SQUARE.to_string(), vec!["--set", "operators.volumes=integrated", "--set", "cloud.layout=lattice", "--set", "cloud.grading=\"0.5\""], vec!["operators.volumes", "cloud.grading"]),
    ];
    for (text, extra, needles) in cases {
        let (code, err) = check_text(&text, &extra);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        for n in needles {
            assert!(err.contains(n), "{extra:?}: {n:?} not in: {err}");
        }
    }
}

#[test]
fn malformed_point_files_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pts.csv"), "x,y\n0.1,0.2\n0.3,oops\n").unwrap();
    std::fs::write(
        dir.path().join("pts.vtu"),
        "<VTKFile type=\"UnstructuredGrid\">truncated",
    )
    .unwrap();
    for (file, needle) in [("pts.csv", "line 3"), ("pts.vtu", "pts.vtu")] {
        let text = SQUARE.replace(
            "layout = \"jittered\"",
            &format!("layout = \"file\"\nfile = \"{file}\""),
        );
        let path = dir.path().join("case.toml");
        std::fs::write(&path, text).unwrap();
        let o = nodal(&["check", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{}", stderr(&o));
    }
}

#[test]
fn a_user_point_file_runs() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("x,y\n");
    for i in 0..10 {
        for j in 0..10 {
            csv.push_str(&format!(
                "{},{}\n",
                0.05 + 0.1 * i as f64,
                0.05 + 0.1 * j as f64
            ));
        }
    }
    std::fs::write(dir.path().join("pts.csv"), csv).unwrap();
    let text = SQUARE.replace(
        "layout = \"jittered\"\njitter = 0.2",
        "layout = \"file\"\nfile = \"pts.csv\"",
    );
    let path = dir.path().join("case.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("out");
    let o = nodal(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        read_json(&out.join("summary.json"))["nodes"].as_u64(),
        Some(100)
    );
}

#[test]
fn help_shows_examples() {
    let o = nodal(&["--help"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("Examples:") && text.contains("nodal run cases/"),
        "{text}"
    );
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    // A cloud, a correction with a sparse Cholesky, a static solve on an embedded cloud, and
    // one on a graded cloud.
    for name in [
        "cloud_square",
        "patch_diffusion_2d_embedded",
        "patch_elasticity_2d",
        "plate_with_hole",
    ] {
        let out = tempfile::tempdir().unwrap();
        let mut frames = Vec::new();
        for threads in ["1", "2"] {
            let dir = out.path().join(threads);
            let case = format!("cases/{name}.toml");
            let o = nodal(&[
                "run",
                &case,
                "--out",
                dir.to_str().unwrap(),
                "--threads",
                threads,
                "-q",
            ]);
            assert!(o.status.success(), "{}", stderr(&o));
            frames.push(std::fs::read(dir.join(format!("{name}_0000.vtp"))).unwrap());
        }
        assert!(frames[0] == frames[1], "{name}: frames differ");
    }
}

#[test]
fn uncorrected_compatibility_defect_grows_like_one_over_h() {
    // docs/theory.md §1: ‖∇*1‖_L2 ∝ h^-1 for linearly consistent gradients on jittered clouds.
    for (case, gradient) in [
        ("cases/operators_square.toml", "rsph1"),
        ("cases/operators_square.toml", "mls"),
        ("cases/operators_disk_embedded.toml", "rsph1"),
        ("cases/operators_disk_embedded.toml", "mls"),
    ] {
        let s = run_summary(case, &["--set", &format!("operators.gradient={gradient}")]);
        let rate = s["study"]["rate_compat_error_l2"].as_f64().unwrap();
        assert!(
            (-1.3..=-0.7).contains(&rate),
            "{case} {gradient}: rate {rate}"
        );
        assert!(s["metrics"]["consistency_error_max"].as_f64().unwrap() <= 1e-10);
    }
}

/// Every uncorrected gradient's defect grows like `h⁻¹` in the interior (`docs/theory.md` §1).
/// SPH and RSPH0 have a second, boundary-layer part (`O(1/h)` over a layer of width `~H`, so
/// `∝ h^-1/2` in L2) that dominates at coarse spacings: over the cases' own spacings
/// (0.1 → 0.0125) their total `rate_compat_error_l2` is −0.58 … −0.73 (the docs/theory.md
/// prototype's own figures, SPH 6.5 → 23.9 and RSPH0 5.3 → 17.4, give −0.63 and −0.57; this
/// code gives 6.26 → 24.0 and 5.04 → 17.4), and the nodes within `H + h` of the boundary hold 55–100 % of `‖∇*1‖²` there.
/// On 0.025 → 0.003125 the interior mean `compat_error_rms_interior` (nodes farther than `2H`
/// from the boundary) has rates −0.99 … −1.05 for all four gradients on both clouds, while
/// the total rate of SPH and RSPH0 is still −0.68 … −0.80. Heavy (1e5 nodes): run with
/// `cargo test --release --test cli -- --ignored`.
#[test]
#[ignore = "heavy: 1e5 nodes, run in release"]
fn every_uncorrected_defect_grows_like_one_over_h_in_the_interior() {
    for case in [
        "cases/operators_square.toml",
        "cases/operators_disk_embedded.toml",
    ] {
        for gradient in ["sph", "rsph0", "rsph1", "mls"] {
            let s = run_summary(
                case,
                &[
                    "--set",
                    &format!("operators.gradient={gradient}"),
                    "--set",
                    "study.spacings=[0.025, 0.0125, 0.00625, 0.003125]",
                ],
            );
            let study = &s["study"];
            let interior = study["rate_compat_error_rms_interior"].as_f64().unwrap();
            assert!(
                (-1.3..=-0.7).contains(&interior),
                "{case} {gradient}: interior rate {interior}"
            );
            let total = study["rate_compat_error_l2"].as_f64().unwrap();
            assert!(
                !matches!(gradient, "sph" | "rsph0") || total > interior + 0.1,
                "{case} {gradient}: the boundary layer makes the total rate {total} shallower than the interior one {interior}"
            );
        }
    }
}

#[test]
fn exact_correction_reaches_round_off_in_2d_and_3d() {
    for (case, extra) in [
        ("cases/operators_box_3d.toml", vec![]),
        (
            "cases/operators_square.toml",
            vec![
                "--set",
                "operators.correction=exact",
                "--set",
                "study.spacings=[0.05, 0.025]",
            ],
        ),
        (
            "cases/operators_disk_embedded.toml",
            vec![
                "--set",
                "operators.correction=exact",
                "--set",
                "study.spacings=[0.05, 0.025]",
            ],
        ),
    ] {
        let s = run_summary(case, &extra);
        let m = &s["metrics"];
        let before = m["compat_error_max_initial"].as_f64().unwrap();
        let after = m["compat_error_max"].as_f64().unwrap();
        assert!(before > 1.0, "{case}: uncorrected defect {before}");
        assert!(
            after <= 1e-10 * before,
            "{case}: corrected {after:.3e} vs {before:.3e}"
        );
        assert!(
            m["consistency_error_max"].as_f64().unwrap() <= 1e-10,
            "{case}"
        );
        assert!(m["precondition_gap"].as_f64().unwrap() <= 1e-12, "{case}");
    }
}

/// Partition-of-unity volumes and their dual gradient on the embedded disk: linearly
/// consistent and compatible to round-off at every spacing, with no correction; SPH on the same
/// volumes is not compatible.
#[test]
fn partition_volume_operators_are_consistent_and_compatible() {
    let case = "cases/operators_pu_volumes.toml";
    let s = run_summary(case, &["--set", "study.spacings=[0.1, 0.05]"]);
    for key in ["consistency_error_max", "compat_error_max"] {
        for value in s["study"][key].as_array().unwrap() {
            assert!(value.as_f64().unwrap() <= 1e-10, "{key}: {value}");
        }
    }
    let volume_sum = s["metrics"]["volume_sum"].as_f64().unwrap();
    let area = std::f64::consts::PI * 0.16;
    assert!((volume_sum / area - 1.0).abs() < 1e-3, "Σ V = {volume_sum}");
    let sph = run_summary(
        case,
        &[
            "--set",
            "study.spacings=[0.05]",
            "--set",
            "operators.gradient=sph",
        ],
    );
    assert!(sph["metrics"]["compat_error_max"].as_f64().unwrap() > 1.0);
}

/// The patch test with partition-of-unity volumes through the CLI: exact to 1e-9 on its 4 × 8
/// integration grid (measured 2.5e-10), wrong by more than 1e-4 on a 2 × 2 grid (7.3e-4).
#[test]
fn partition_volume_patch_test_depends_on_the_integration_grid() {
    let case = "cases/patch_pu_volumes.toml";
    let fine = run_summary(case, &[]);
    let error = fine["metrics"]["error_max_rel"].as_f64().unwrap();
    assert!(error <= 1e-9, "4x8 grid: {error:.3e}");
    let coarse = run_summary(
        case,
        &[
            "--set",
            "operators.integration_cells=2",
            "--set",
            "operators.integration_order=2",
        ],
    );
    let error = coarse["metrics"]["error_max_rel"].as_f64().unwrap();
    assert!(error >= 1e-4, "2x2 grid: {error:.3e}");
}

#[test]
fn integrated_volumes_need_a_boundary_quadrature() {
    let patch = std::fs::read_to_string("cases/patch_pu_volumes.toml").unwrap();
    let holed = patch.replace(
        "[domain]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]",
        "[domain]\nshape = \"difference\"\nbase = { shape = \"box\", min = [0.0, 0.0], max = [1.0, 1.0] }\nminus = [{ shape = \"disk\", centre = [0.5, 0.5], radius = 0.2 }]",
    );
    assert_ne!(holed, patch);
    let (code, err) = check_text(&holed, &[]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("operators.volumes") && err.contains("quadrature"),
        "{err}"
    );
}

#[test]
fn approximate_correction_keeps_the_defect_bounded() {
    // docs/theory.md §3: ‖∇̃*1‖ = O(1) instead of O(1/h); here the target is 1. The embedded disk
    // uses boundary points (the coupled system of matrix volumes); its uncorrected defect grows
    // 2.1 → 10.9 over the study, the corrected one stays at 0.74–0.97 (2–5 iterations).
    for (case, uncorrected_floor) in [
        ("cases/operators_square.toml", 3.0),
        ("cases/operators_disk_embedded.toml", 2.0),
    ] {
        let s = run_summary(
            case,
            &[
                "--set",
                "operators.correction=approximate",
                "--set",
                "operators.correction_tolerance=1.0",
            ],
        );
        let study = &s["study"];
        for (after, before) in study["compat_error_l2"]
            .as_array()
            .unwrap()
            .iter()
            .zip(study["compat_error_l2_initial"].as_array().unwrap())
        {
            let (after, before) = (after.as_f64().unwrap(), before.as_f64().unwrap());
            assert!(
                after <= 1.0 && before > uncorrected_floor,
                "{case}: {after} (uncorrected {before})"
            );
        }
        assert!(s["metrics"]["consistency_error_max"].as_f64().unwrap() <= 1e-10);
    }
}
