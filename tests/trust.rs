//! A run that can be trusted (issue 15): a result that is not finite is never reported as a
//! success, a run that could never finish is refused before it starts, bad point files are
//! refused, one run at a time writes a folder, and a restart can extend a run.

mod common;

use std::path::Path;

use common::{nodal, read_json, run_case, stderr};

/// Sources and parameters whose solution is not finite stop the run with exit 1 and say which
/// field is not finite; no summary is written.
#[test]
fn a_result_that_is_not_finite_is_not_a_success() {
    let diffusion = [
        "diffusion.source=\"0/0\"",
        "diffusion.source=\"sqrt(-1)\"",
        "diffusion.source=\"exp(exp(exp(x+10)))\"",
        "diffusion.conductivity=1e308",
    ];
    let runs = diffusion
        .iter()
        .map(|set| ("cases/poisson_square.toml", *set))
        .chain([("cases/patch_elasticity_2d.toml", "elasticity.young=1e300")]);
    for (case, set) in runs {
        let (o, _out, dir) = run_case(case, &["--set", set]);
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{set}: {message}");
        assert!(message.contains("is not finite"), "{set}: {message}");
        assert!(message.contains("field `"), "{set}: {message}");
        assert!(
            !dir.join("summary.json").exists(),
            "{set}: a summary was written"
        );
    }
}

/// An end time, a CFL number or a modulus that asks for more steps than `--max-steps` is
/// refused at once (exit 2, naming `dynamics.end_time` and the step count), before any file is
/// written; the estimate is said for a run that goes ahead.
#[test]
fn a_run_that_could_never_finish_is_refused() {
    for set in [
        "dynamics.end_time=1e9",
        "dynamics.cfl=1e-300",
        "dynamics.young=1e300",
    ] {
        let (o, _out, dir) = run_case("cases/oscillating_plate.toml", &["--set", set]);
        let message = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{set}: {message}");
        assert!(message.contains("dynamics.end_time"), "{set}: {message}");
        assert!(message.contains("--max-steps"), "{set}: {message}");
        assert!(!dir.exists(), "{set}: wrote {}", dir.display());
    }
    let (o, _out, _dir) = run_case(
        "cases/oscillating_plate.toml",
        &["--set", "dynamics.end_time=0.001", "--max-steps", "10"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("o");
    let o = common::nodal(&[
        "run",
        "cases/oscillating_plate.toml",
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "dynamics.end_time=0.001",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("steps of"), "{}", stderr(&o));
}

/// Runs the 2D cloud case on the point file `csv`: its output and stderr.
fn run_point_file(csv: &str) -> (std::process::Output, String, bool) {
    let out = tempfile::tempdir().unwrap();
    let points = out.path().join("points.csv");
    std::fs::write(&points, csv).unwrap();
    let case = format!(
        "[case]\nname = \"file\"\nproblem = \"cloud\"\ndimension = 2\n\
         [cloud]\nspacing = 0.2\nlayout = \"file\"\nfile = {:?}\n",
        points.to_str().unwrap()
    );
    let (o, _out, dir) = common::run_text(&case, &[]);
    let message = stderr(&o);
    (o, message, dir.exists())
}

/// A point file with two copies of a point is refused (exit 2, naming `cloud.file` and the
/// points), where it gave each copy a full volume before; so are a non-zero `z` in a 2D case
/// and a boundary flag that is neither 0 nor 1 (naming the file and the line).
#[test]
fn bad_point_files_are_refused() {
    let bad = [
        (
            "x,y\n0.1,0.1\n0.5,0.5\n0.9,0.2\n0.5,0.5\n0.3,0.8\n",
            "cloud.file: points 1 and 3 coincide",
        ),
        (
            "x,y,z\n0.1,0.1,0\n0.5,0.5,0.25\n0.9,0.2,0\n",
            "points.csv: line 3: z = 0.25 but the case is 2D",
        ),
        (
            "x,y,boundary\n0.1,0.1,0\n0.5,0.5,7\n0.9,0.2,1\n",
            "points.csv: line 3: boundary flag 7 is not 0 or 1",
        ),
        (
            "x,y\n0.5,0.5\n",
            "cloud.file: the 1 point(s) do not span 2D space",
        ),
        ("x,y\n0.1,0.1\n0.9,0.2\n", "they lie on a line"),
        (
            "x,y\n0,0\n0.2,0.1\n0.4,0.2\n0.8,0.4\n",
            "they lie on a line",
        ),
    ];
    for (csv, expected) in bad {
        let (o, message, wrote) = run_point_file(csv);
        assert_eq!(o.status.code(), Some(2), "{message}");
        assert!(message.contains(expected), "{message}");
        assert!(!wrote, "{message}");
    }
    let (o, message, _) = run_point_file("x,y,z,boundary\n0.1,0.1,0,1\n0.5,0.5,0,0\n0.9,0.2,0,1\n");
    assert!(o.status.success(), "{message}");
}

/// A cloud too coarse for its domain or for the spacing it declares is bad input naming the
/// key (it was exit 1 with "Voronoi cells are not certified"), and so is an `--out` that is a
/// file; nothing is written.
#[test]
fn a_cloud_too_coarse_and_an_unusable_out_are_named() {
    let (o, _out, dir) = run_case(
        "cases/patch_diffusion_2d.toml",
        &["--set", "cloud.spacing=0.99"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("cloud.spacing: spacing 0.99 leaves fewer than three nodes"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.exists());
    let out = tempfile::tempdir().unwrap();
    let corners = out.path().join("corners.csv");
    std::fs::write(&corners, "x,y,boundary\n0,0,1\n1,0,1\n0,1,1\n1,1,1\n").unwrap();
    let file = format!("cloud.file={:?}", corners.to_str().unwrap());
    let (o, _out, dir) = run_case(
        "cases/patch_diffusion_2d.toml",
        &["--set", "cloud.layout=\"file\"", "--set", &file],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("cloud.file: no stencil up to radius"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.exists());
    let o = nodal(&[
        "run",
        "cases/poisson_square.toml",
        "-q",
        "--out",
        corners.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("is a file, not a folder"),
        "{}",
        stderr(&o)
    );
}

/// A folder locked by a running nodal is refused at once (exit 2, naming the process) and left
/// as it was; a lock left by a process that no longer runs is taken over, and a finished run
/// leaves no lock.
#[test]
fn a_locked_output_folder_is_refused_and_a_stale_lock_taken_over() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("o");
    std::fs::create_dir_all(&dir).unwrap();
    let lock = dir.join(".nodal.lock");
    let run = || {
        common::nodal(&[
            "run",
            "cases/cloud_square.toml",
            "--out",
            dir.to_str().unwrap(),
            "-q",
        ])
    };
    let holder = std::process::id().to_string();
    std::fs::write(&lock, &holder).unwrap();
    let o = run();
    let message = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{message}");
    assert!(message.contains(&format!("process {holder}")), "{message}");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "wrote beside the lock"
    );
    std::fs::write(&lock, "4194303").unwrap();
    let o = run();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("summary.json").exists());
    assert!(!lock.exists(), "the lock stayed");
}

/// `--restart` with a later `dynamics.end_time` goes on to it: the frames of the new schedule
/// after the old end are written after the old ones and listed in the `.pvd`, the checkpoint
/// and the summary are at the new end, and the last frame is the one of a run made to the new
/// end at once. An end time before the checkpoint's is refused (exit 2, nothing written).
#[test]
fn a_restart_with_a_later_end_time_extends_the_run() {
    let out = tempfile::tempdir().unwrap();
    let (whole, cut) = (out.path().join("whole"), out.path().join("cut"));
    let run = |dir: &Path, extra: &[&str]| {
        let mut args = vec!["run", "cases/oscillating_plate.toml", "--out"];
        args.extend([dir.to_str().unwrap(), "-q", "--set", "dynamics.frames=4"]);
        args.extend(extra);
        nodal(&args)
    };
    let o = run(&whole, &["--set", "dynamics.end_time=0.004"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&cut, &["--set", "dynamics.end_time=0.002"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let restart = |end: &str| {
        let end_time = format!("dynamics.end_time={end}");
        nodal(&[
            "run",
            "--restart",
            cut.to_str().unwrap(),
            "-q",
            "--set",
            &end_time,
        ])
    };
    let o = restart("0.001");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("dynamics.end_time"), "{}", stderr(&o));
    let o = restart("0.004");
    assert!(o.status.success(), "{}", stderr(&o));
    // Frames 0–4 of the first run, then frames 3 and 4 of the new schedule (4 over 0.004 s).
    let pvd = std::fs::read_to_string(cut.join("oscillating_plate.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 7, "{pvd}");
    assert!(pvd.contains("oscillating_plate_0006.vtp"), "{pvd}");
    let a = std::fs::read(whole.join("oscillating_plate_0004.vtp")).unwrap();
    let b = std::fs::read(cut.join("oscillating_plate_0006.vtp")).unwrap();
    assert!(
        a == b,
        "the last frame differs from the uninterrupted run's"
    );
    let (a, b) = (
        read_json(&whole.join("checkpoint.json")),
        read_json(&cut.join("checkpoint.json")),
    );
    assert_eq!(a["time"], b["time"]);
    assert_eq!(
        read_json(&whole.join("summary.json"))["metrics"]["steps"],
        read_json(&cut.join("summary.json"))["metrics"]["steps"]
    );
}

/// Spawns `nodal run cases/oscillating_plate.toml` into `dir` with `sets`.
#[cfg(unix)]
fn spawn_plate(dir: &Path, sets: &[&str]) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_nodal"))
        .args(["run", "cases/oscillating_plate.toml", "-q", "--out"])
        .arg(dir)
        .args(sets)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// The step of `dir/checkpoint.json` once it exists.
#[cfg(unix)]
fn checkpoint_step(dir: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(dir.join("checkpoint.json")).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    json["step"].as_u64()
}

#[cfg(unix)]
fn signal(child: &std::process::Child, name: &str) {
    let status = std::process::Command::new("kill")
        .args([name, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// SIGTERM (what `timeout` and batch schedulers send) stops a dynamics run as Ctrl-C does: the
/// step finishes, a frame and a checkpoint are written, exit status 130.
#[cfg(unix)]
#[test]
fn sigterm_saves_a_checkpoint_like_ctrl_c() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("o");
    let child = spawn_plate(&dir, &["--set", "dynamics.end_time=0.05"]);
    while checkpoint_step(&dir).is_none() {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    signal(&child, "-TERM");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("--restart"), "{}", stderr(&o));
    assert!(checkpoint_step(&dir).unwrap() > 0);
    assert!(!dir.join("summary.json").exists());
}

/// `dynamics.checkpoint_every` writes checkpoints between the frames: a run killed (SIGKILL,
/// nothing saved on the way out) between two frames goes on from the last one, and ends as the
/// uninterrupted run does, bit for bit. A bad interval is refused, naming the key.
#[cfg(unix)]
#[test]
fn checkpoints_between_frames_survive_a_kill() {
    let out = tempfile::tempdir().unwrap();
    let (whole, cut) = (out.path().join("whole"), out.path().join("cut"));
    let sets = [
        "--set",
        "dynamics.end_time=0.02",
        "--set",
        "dynamics.frames=1",
        "--set",
        "dynamics.checkpoint_every=20",
    ];
    let mut args = vec!["run", "cases/oscillating_plate.toml", "-q", "--out"];
    args.push(whole.to_str().unwrap());
    args.extend(sets);
    let o = nodal(&args);
    assert!(o.status.success(), "{}", stderr(&o));

    let mut child = spawn_plate(&cut, &sets);
    while checkpoint_step(&cut).is_none_or(|step| step < 40) {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!cut.join("summary.json").exists(), "the run ended first");
    let saved = checkpoint_step(&cut).unwrap();
    assert_eq!(saved % 20, 0, "checkpoint at step {saved}");

    let o = nodal(&["run", "--restart", cut.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for file in [
        "oscillating_plate.pvd",
        "oscillating_plate_0001.vtp",
        "energy.csv",
        "probes.csv",
    ] {
        let a = std::fs::read(whole.join(file)).unwrap();
        let b = std::fs::read(cut.join(file)).unwrap();
        assert!(a == b, "{file} differs after the restart");
    }

    for bad in ["0", "-3", "\"ten minutes\"", "\"10 days\"", "1.5"] {
        let set = format!("dynamics.checkpoint_every={bad}");
        let (o, _out, dir) = run_case("cases/oscillating_plate.toml", &["--set", &set]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("dynamics.checkpoint_every"),
            "{bad}: {}",
            stderr(&o)
        );
        assert!(!dir.exists(), "{bad}: wrote {}", dir.display());
    }
}

/// Bad input found when the operators are built (a condition region that holds no boundary
/// sample, no Dirichlet condition, free rigid modes, a signed distance that is not one) is
/// refused by `nodal check` as by `nodal run`, with the same message; a study whose second run
/// finds it writes nothing, not even the first run.
#[test]
fn check_refuses_what_run_refuses_and_a_study_writes_nothing_first() {
    let thin_left = r#"regions.left={shape="box", min=[-1.0, 0.42], max=[0.01, 0.46]}"#;
    let refused: [(&str, &[&str], &str); 4] = [
        (
            "cases/patch_diffusion_2d.toml",
            &["--set", "study.spacings=[0.05, 0.25]", "--set", thin_left],
            "boundary_conditions[0].region: \"left\" holds no boundary sample at spacing 0.25",
        ),
        (
            "cases/poisson_square.toml",
            &[
                "--set",
                r#"boundary_conditions=[{region="all", type="neumann", value="exact"}]"#,
            ],
            "boundary_conditions: no Dirichlet condition",
        ),
        (
            "cases/patch_elasticity_2d.toml",
            &[
                "--set",
                r#"boundary_conditions=[{region="left", type="displacement", value=[0.0, "free"]}]"#,
            ],
            "leave 1 of the 3 rigid-body modes free",
        ),
        (
            "cases/notched_bar_3d.toml",
            &[
                "--set",
                "domain.minus=[{ shape = \"cylinder\", start = [0.0, 0.0, 1.45], end = [0.0, \
                 9007199254740993, 1.55], radius = 1.0 }]",
            ],
            "domain: the signed distance of the domain jumps",
        ),
    ];
    for (case, sets, expected) in refused {
        let mut args = vec!["check", case, "-q"];
        args.extend(sets);
        let o = nodal(&args);
        assert_eq!(o.status.code(), Some(2), "check {case}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(expected),
            "check {case}: {}",
            stderr(&o)
        );
        let (o, _out, dir) = run_case(case, sets);
        assert_eq!(o.status.code(), Some(2), "run {case}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "run {case}: {}", stderr(&o));
        assert!(!dir.exists(), "run {case} wrote {}", dir.display());
    }
}

/// `nodal check` of a dynamics case builds its operators and starts its run, so a condition
/// whose region holds no particle and a run too long for `--max-steps` are refused by `check`
/// as by `run`.
#[test]
fn check_of_a_dynamics_case_starts_the_run() {
    for (sets, expected) in [
        (
            r#"regions.clamp={shape="box", min=[5.0, 5.0], max=[6.0, 6.0]}"#,
            "boundary_conditions[0].region",
        ),
        ("dynamics.end_time=1e9", "--max-steps"),
    ] {
        let o = nodal(&["check", "cases/oscillating_plate.toml", "-q", "--set", sets]);
        assert_eq!(o.status.code(), Some(2), "{sets}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{sets}: {}", stderr(&o));
    }
}

/// A run into a folder that holds an earlier run's output removes that output (listed in the
/// folder's `.nodal.manifest`) before it writes, and nothing else: a 5-frame run after a
/// 10-frame one leaves frames 0–5, a 2-run study after a 3-run one leaves `run_0/`, `run_1/`,
/// and a file of the user's stays.
#[test]
fn a_new_run_removes_the_earlier_outputs_and_nothing_else() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("o");
    let plate = |frames: &str| {
        let frames = format!("dynamics.frames={frames}");
        let args = ["run", "cases/oscillating_plate.toml", "-q", "--out"];
        let mut args = args.to_vec();
        args.extend([dir.to_str().unwrap(), "--set", "dynamics.end_time=0.001"]);
        args.extend(["--set", &frames]);
        let o = nodal(&args);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    plate("10");
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    plate("5");
    let frames = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension() == Some("vtp".as_ref()))
        .count();
    assert_eq!(frames, 6, "frames of the earlier run stayed");
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );

    let study = out.path().join("s");
    let run_study = |spacings: &str| {
        let set = format!("study.spacings={spacings}");
        let o = nodal(&[
            "run",
            "cases/cloud_disk_embedded.toml",
            "-q",
            "--out",
            study.to_str().unwrap(),
            "--set",
            &set,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    };
    run_study("[0.2, 0.1, 0.05]");
    assert!(study.join("run_2").is_dir());
    run_study("[0.2, 0.1]");
    assert!(study.join("run_1").is_dir());
    assert!(
        !study.join("run_2").exists(),
        "the earlier study's run_2 stayed"
    );
}

/// The tables are written as the run goes, not only at its end: a run killed (SIGKILL) after its
/// second frame has left `energy.csv` and `probes.csv` with their rows so far.
#[cfg(unix)]
#[test]
fn the_tables_grow_with_the_run() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("killed");
    let mut child = spawn_plate(&dir, &["--set", "dynamics.frames=200"]);
    while !dir.join("oscillating_plate_0001.vtp").exists() {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!dir.join("summary.json").exists(), "the run ended first");
    for table in ["energy.csv", "probes.csv"] {
        let text = std::fs::read_to_string(dir.join(table)).unwrap();
        assert!(text.lines().count() >= 2, "{table}: {text}");
    }
}

/// A case whose `cloud.file` is relative to the case file restarts from its output folder:
/// `case.resolved.toml` names the point file by its absolute path.
#[test]
fn a_restart_finds_a_point_file_relative_to_the_case() {
    let out = tempfile::tempdir().unwrap();
    let cases = out.path().join("cases");
    std::fs::create_dir(&cases).unwrap();
    let mut points = String::from("x,y\n");
    for i in -20..=20 {
        for j in -20..=20 {
            let (x, y) = (0.005 * f64::from(i), 0.005 * f64::from(j));
            if x * x + y * y < 0.1 * 0.1 {
                points.push_str(&format!("{x},{y}\n"));
            }
        }
    }
    std::fs::write(cases.join("disk.csv"), points).unwrap();
    let mut case: toml::Table =
        toml::from_str(&std::fs::read_to_string("cases/free_body_rest.toml").unwrap()).unwrap();
    let cloud = case["cloud"].as_table_mut().unwrap();
    cloud.insert("layout".into(), "file".into());
    cloud.insert("file".into(), "disk.csv".into());
    let path = cases.join("disk.toml");
    std::fs::write(&path, toml::to_string(&case).unwrap()).unwrap();
    let dir = out.path().join("run");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "run",
            path.to_str().unwrap(),
            "-q",
            "--out",
            dir.to_str().unwrap(),
        ];
        args.extend(extra);
        nodal(&args)
    };
    let o = run(&["--set", "dynamics.end_time=0.002"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = nodal(&[
        "run",
        "--restart",
        dir.to_str().unwrap(),
        "-q",
        "--set",
        "dynamics.end_time=0.004",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = read_json(&dir.join("summary.json"));
    assert!(s["metrics"]["end_time"].as_f64().unwrap() >= 0.004 - 1e-12);
}

/// `nodal check` says how long a dynamics run will take before it is started: the step count,
/// the wall time from a few steps timed, and a warning past an hour (the plate in steel).
#[test]
fn check_says_how_long_a_dynamics_run_will_take() {
    let o = nodal(&["check", "cases/oscillating_plate.toml"]);
    let said = stderr(&o);
    assert!(o.status.success(), "{said}");
    assert!(
        said.contains("steps of") && said.contains("of wall time"),
        "{said}"
    );
    assert!(!said.contains("warning: this run will take"), "{said}");
    let o = nodal(&[
        "check",
        "cases/oscillating_plate.toml",
        "--set",
        "dynamics.young=2e11",
    ]);
    let said = stderr(&o);
    assert!(o.status.success(), "{said}");
    // Δt = cfl h / √(c_d² + c_hg²), c_d² = E (1 − ν) / ((1 + ν)(1 − 2ν) ρ₀): at least t c_d /
    // (cfl h) = 2.563e7 steps, a few per cent more with the hourglass (26 950 808 measured).
    let rest = &said[said.find("about ").unwrap() + 6..];
    let steps: f64 = rest[..rest.find(' ').unwrap()].parse().unwrap();
    let least = (2e11 * 0.6025 / (1.3975 * 0.205 * 1000.0_f64)).sqrt() / (0.4 * 0.002);
    assert!(
        steps >= least && steps < 1.1 * least,
        "{steps} against {least}"
    );
    assert!(said.contains("warning: this run will take"), "{said}");
}
