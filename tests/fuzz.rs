//! A mutation fuzzer for the case parser and its checks (issue 15): the shipped cases with one
//! to three values replaced by hostile ones (zero, negative, huge, tiny, the wrong type, a
//! string of garbage, an empty table or list, a deleted key), each given to `nodal check`, and
//! the cheap ones (2D statics) to `nodal run`. Every answer must be a clean one: exit 0, 1 (run
//! only) or 2 with a message, within a time limit — never a panic, a signal or a hang — and a
//! run that succeeds has a summary (whose numbers are finite by construction: JSON holds no
//! other).
//!
//! Bounded by time: `NODAL_FUZZ_SECONDS` (default 120), seed `NODAL_FUZZ_SEED` (default 1):
//! `NODAL_FUZZ_SECONDS=120 cargo test --release --test fuzz -- --ignored`.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Longest a `check` or a `run` of a mutated case may take before it counts as a hang.
const TIME_LIMIT: Duration = Duration::from_secs(90);

/// The nodes a mutated case may ask for (keeps every answer quick).
const MAX_NODES: &str = "30000";

/// A hostile value for a leaf of a case.
fn hostile(rng: &mut ChaCha8Rng) -> Option<toml::Value> {
    use toml::Value as V;
    let pick = rng.random_range(0..17);
    Some(match pick {
        0 => V::Integer(0),
        1 => V::Integer(-1),
        2 => V::Float(1e300),
        3 => V::Float(-1e300),
        4 => V::Float(1e-300),
        5 => V::Integer(9_007_199_254_740_993),
        6 => V::String("nan".into()),
        7 => V::String(String::new()),
        8 => V::String("0/0".into()),
        9 => V::Boolean(true),
        10 => V::Array(Vec::new()),
        11 => V::Array(vec![
            V::Float(1.0),
            V::Float(2.0),
            V::Float(3.0),
            V::Float(4.0),
        ]),
        12 => V::Table(toml::Table::new()),
        13 => V::String("x".repeat(10_000)),
        14 => V::Float(rng.random_range(-2.0..2.0)),
        15 => V::String("sqrt(-1)".into()),
        _ => return None,
    })
}

/// The paths of every leaf of `value` (keys and array indices).
fn leaves(value: &toml::Value, path: Vec<String>, out: &mut Vec<Vec<String>>) {
    match value {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let mut p = path.clone();
                p.push(k.clone());
                leaves(v, p, out);
            }
        }
        toml::Value::Array(a) if !a.is_empty() => {
            for (i, v) in a.iter().enumerate() {
                let mut p = path.clone();
                p.push(i.to_string());
                leaves(v, p, out);
            }
        }
        _ => out.push(path),
    }
}

/// Replaces (or, with `None`, removes) the leaf at `path` of `value`.
fn set(value: &mut toml::Value, path: &[String], new: Option<toml::Value>) {
    let (last, parents) = path.split_last().expect("a leaf path");
    let mut here = value;
    for key in parents {
        here = match here {
            toml::Value::Table(t) => t.get_mut(key).expect("a leaf path"),
            toml::Value::Array(a) => &mut a[key.parse::<usize>().expect("an index")],
            _ => unreachable!("leaves go through tables and arrays"),
        };
    }
    match (here, new) {
        (toml::Value::Table(t), Some(v)) => {
            t.insert(last.clone(), v);
        }
        (toml::Value::Table(t), None) => {
            t.remove(last);
        }
        (toml::Value::Array(a), Some(v)) => a[last.parse::<usize>().expect("an index")] = v,
        (toml::Value::Array(a), None) => {
            a.remove(last.parse::<usize>().expect("an index"));
        }
        _ => unreachable!("leaves hang from tables and arrays"),
    }
}

/// Runs `nodal ARGS` with the time limit: its exit code and stderr, or `None` on a hang.
fn nodal_limited(args: &[&str]) -> Option<(Option<i32>, String)> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_nodal"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the nodal binary runs");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("waits").is_some() {
            let o = child.wait_with_output().expect("output");
            return Some((
                o.status.code(),
                String::from_utf8_lossy(&o.stderr).into_owned(),
            ));
        }
        if start.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
#[ignore = "fuzzing: bounded by NODAL_FUZZ_SECONDS (default 120), run in release"]
fn mutated_cases_get_clean_answers() {
    let seconds: u64 = std::env::var("NODAL_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(120);
    let seed: u64 = std::env::var("NODAL_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cases: Vec<_> = std::fs::read_dir(root.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension() == Some("toml".as_ref()))
        .collect();
    cases.sort();
    let work = tempfile::tempdir().unwrap();
    let start = Instant::now();
    let (mut checked, mut ran) = (0, 0);
    let mut failures = Vec::new();
    while start.elapsed() < Duration::from_secs(seconds) {
        let case = &cases[rng.random_range(0..cases.len())];
        let mut value: toml::Value =
            toml::from_str(&std::fs::read_to_string(case).unwrap()).unwrap();
        let mut changes = Vec::new();
        for _ in 0..rng.random_range(1..=3) {
            let mut current = Vec::new();
            leaves(&value, Vec::new(), &mut current);
            if current.is_empty() {
                break;
            }
            let path = current[rng.random_range(0..current.len())].clone();
            let new = hostile(&mut rng);
            changes.push(format!(
                "{} = {}",
                path.join("."),
                new.as_ref().map_or("(removed)".into(), |v| {
                    v.to_string().chars().take(40).collect::<String>()
                })
            ));
            set(&mut value, &path, new);
        }
        let file = work.path().join(format!("mutant_{checked}.toml"));
        std::fs::write(&file, toml::to_string(&value).unwrap()).unwrap();
        let file = file.to_str().unwrap();
        let label = format!("{} with {}", case.display(), changes.join(", "));
        checked += 1;
        match nodal_limited(&["check", file, "-q", "--max-nodes", MAX_NODES]) {
            None => failures.push(format!("check hangs: {label}")),
            Some((Some(0 | 2), message)) if !message.contains("panicked") => {}
            Some((code, message)) => {
                failures.push(format!("check exits {code:?}: {label}: {message}"));
            }
        }
        let section = |key: &str| value.get("case").and_then(|c| c.get(key)).cloned();
        let cheap = section("dimension").and_then(|d| d.as_integer()) == Some(2)
            && section("problem").is_some_and(|p| p.as_str() != Some("dynamics"));
        if cheap && rng.random_bool(0.3) {
            ran += 1;
            let out = work.path().join(format!("out_{checked}"));
            let args = ["run", file, "-q", "--max-nodes", MAX_NODES, "--out"];
            let mut args = args.to_vec();
            args.push(out.to_str().unwrap());
            match nodal_limited(&args) {
                None => failures.push(format!("run hangs: {label}")),
                Some((Some(0), _)) if !out.join("summary.json").exists() => {
                    failures.push(format!("run succeeds without a summary: {label}"));
                }
                Some((Some(0..=2), message)) if !message.contains("panicked") => {}
                Some((code, message)) => {
                    failures.push(format!("run exits {code:?}: {label}: {message}"));
                }
            }
            let _ = std::fs::remove_dir_all(&out);
        }
    }
    println!("fuzz (seed {seed}): {checked} mutated cases checked, {ran} run");
    assert!(
        failures.is_empty(),
        "{} of {checked} mutated cases (seed {seed}) got no clean answer:\n{}",
        failures.len(),
        failures
            .iter()
            .map(|f| f.chars().take(2000).collect::<String>())
            .collect::<Vec<_>>()
            .join("\n")
    );
}
