//! A run you can watch (issue 16): the estimate of the time left, said as the run goes.

mod common;

use common::{nodal, read_json, stderr};

/// On the shipped plate, the first estimate of the run — `N steps took T s: about R s more to
/// the end`, said after two seconds of stepping (the progress bar's ETA on a terminal) — is
/// within a factor 2 of the stepping time the summary reports (measured: 2.0 + 17 s said,
/// 18.5 s taken).
#[test]
#[ignore = "release: the shipped plate, 20 s"]
fn the_time_left_is_said_within_a_factor_two() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("plate");
    let o = nodal(&[
        "run",
        "cases/oscillating_plate.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let said = stderr(&o);
    assert!(o.status.success(), "{said}");
    let line = said
        .lines()
        .find(|l| l.contains("more to the end"))
        .unwrap_or_else(|| panic!("no estimate in: {said}"));
    let number = |after: &str, before: &str| -> f64 {
        let start = line.find(after).unwrap() + after.len();
        let end = start + line[start..].find(before).unwrap();
        line[start..end]
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("{line}"))
    };
    let predicted = number("took", "s:") + number("about", "s more");
    let stepping = read_json(&dir.join("summary.json"))["timings"]["stepping"]
        .as_f64()
        .unwrap();
    eprintln!("{line}: {predicted} s predicted, {stepping} s taken");
    assert!(
        predicted <= 2.0 * stepping && stepping <= 2.0 * predicted,
        "{predicted} s predicted, {stepping} s taken"
    );
}
