//! Parameter studies (`[study]` with `key` and `values`): one run per value, a table of which
//! held, and bad values refused before anything is written.

mod common;

use common::{read_json, run_text, stderr};

/// `cases/cloud_square.toml` with a parameter study over `operators.support`.
fn support_study(values: &str, extra: &str) -> String {
    let case = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/cloud_square.toml"
    ))
    .unwrap();
    format!("{case}\n[study]\nkey = \"operators.support\"\nvalues = {values}\n{extra}\n")
}

/// Runs `case_text`: (exit code, stderr, the temporary folder holding the output `o/`).
fn run_study(case_text: &str) -> (i32, String, tempfile::TempDir) {
    let (o, out, _) = run_text(case_text, &[]);
    (o.status.code().unwrap_or(-1), stderr(&o), out)
}

#[test]
fn a_parameter_study_runs_once_per_value_and_tabulates_the_runs() {
    let reference = "[study.reference]\nneighbours_mean = 20.0";
    let (code, err, dir) = run_study(&support_study("[2.0, 3.0]", reference));
    assert_eq!(code, 0, "{err}");
    let out = dir.path().join("o");
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["key"], "operators.support");
    let runs = s["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    let mut means = Vec::new();
    for (k, run) in runs.iter().enumerate() {
        assert_eq!(run["directory"], format!("run_{k}"));
        assert_eq!(run["completed"], true);
        assert_eq!(run["held"], true);
        let own = read_json(&out.join(format!("run_{k}")).join("summary.json"));
        let mean = own["metrics"]["neighbours_mean"].as_f64().unwrap();
        assert_eq!(run["metrics"]["neighbours_mean"].as_f64(), Some(mean));
        let error = run["metrics"]["error_neighbours_mean"].as_f64().unwrap();
        assert!((error - (mean / 20.0 - 1.0)).abs() < 1e-12);
        means.push(mean);
    }
    // The key reached each run: a wider support holds more neighbours.
    assert!(means[1] > 1.5 * means[0], "{means:?}");
    let table = std::fs::read_to_string(out.join("study.csv")).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 3, "{table}");
    assert!(lines[0].starts_with("operators.support,completed,held,"));
    assert!(lines[0].ends_with("error_neighbours_mean"), "{}", lines[0]);
}

#[test]
fn a_bad_value_of_a_parameter_study_exits_2_and_writes_nothing() {
    let (code, err, dir) = run_study(&support_study("[2.0, -1.0]", ""));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("study.values[1]") && err.contains("operators.support"),
        "{err}"
    );
    assert!(
        !dir.path().join("o").exists(),
        "a refused study wrote its folder"
    );
}

#[test]
fn a_study_takes_spacings_or_a_key_not_both() {
    let text = support_study("[2.0]", "spacings = [0.1]")
        .replace("\nspacings = [0.1]", "")
        .replace("[study]\n", "[study]\nspacings = [0.1]\n");
    let (code, err, dir) = run_study(&text);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("study") && err.contains("not both"), "{err}");
    assert!(!dir.path().join("o").exists());
    let (code, err, _) = run_study(&support_study("[]", ""));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("study.values"), "{err}");
}
