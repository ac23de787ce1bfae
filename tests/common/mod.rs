//! Helpers shared by the end-to-end tests: run the `nodal` binary, read its summary.

#![allow(dead_code)]

#[cfg(unix)]
pub mod restart;
pub mod surfaces;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tempfile::TempDir;

/// Runs `nodal ARGS` from the repository root.
pub fn nodal(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nodal"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the nodal binary runs")
}

/// The standard error of a run, as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A JSON file.
pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Runs `nodal run case --out DIR -q extra…` into `DIR`, a folder (not yet created) inside a
/// new temporary one: the output, the temporary folder (removed when dropped) and `DIR`.
pub fn run_case(case: &str, extra: &[&str]) -> (Output, TempDir, PathBuf) {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("o");
    let mut args = vec!["run", case, "--out", dir.to_str().unwrap(), "-q"];
    args.extend_from_slice(extra);
    (nodal(&args), out, dir)
}

/// [`run_case`] on a case given as text (written to `case.toml` in the temporary folder).
pub fn run_text(case_text: &str, extra: &[&str]) -> (Output, TempDir, PathBuf) {
    let out = tempfile::tempdir().unwrap();
    let path = out.path().join("case.toml");
    std::fs::write(&path, case_text).unwrap();
    let dir = out.path().join("o");
    let mut args = vec![
        "run",
        path.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    (nodal(&args), out, dir)
}

/// Runs `case` quietly into a temporary folder with `extra` options; its `summary.json`.
///
/// A shipped case run as it is (no `extra`) goes to `$NODAL_CASE_OUTPUTS/<case stem>` instead
/// when that variable is set, and stays there: `.ci/run` reads those frames with VTK and does
/// not run the case a second time.
pub fn run_summary(case: &str, extra: &[&str]) -> serde_json::Value {
    if extra.is_empty() {
        let (_guard, dir) = run_shipped(case);
        return read_json(&dir.join("summary.json"));
    }
    let (o, _out, dir) = run_case(case, extra);
    assert!(o.status.success(), "{case}: {}", stderr(&o));
    read_json(&dir.join("summary.json"))
}

/// Runs the shipped `case` as it is, quietly; the folder of its outputs, with the temporary
/// folder that holds it (dropped with it), or `$NODAL_CASE_OUTPUTS/<case stem>` (kept) when
/// that variable is set.
pub fn run_shipped(case: &str) -> (Option<TempDir>, PathBuf) {
    if let Some(keep) = std::env::var_os("NODAL_CASE_OUTPUTS") {
        let stem = Path::new(case).file_stem().unwrap();
        let dir = Path::new(&keep).join(stem);
        let o = nodal(&["run", case, "--out", dir.to_str().unwrap(), "-q"]);
        assert!(o.status.success(), "{case}: {}", stderr(&o));
        return (None, dir);
    }
    let (o, out, dir) = run_case(case, &[]);
    assert!(o.status.success(), "{case}: {}", stderr(&o));
    (Some(out), dir)
}

/// `nodal check case -q` with the points of `points` as its cloud (`cloud.layout = "file"`).
pub fn check_point_file(case: &str, points: &Path) -> Output {
    let file = format!("cloud.file={:?}", points.to_str().unwrap());
    let layout = "cloud.layout=\"file\"";
    nodal(&["check", case, "-q", "--set", layout, "--set", &file])
}
