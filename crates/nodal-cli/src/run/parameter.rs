//! A parameter study: one run of the case per value of `study.key`, each in `run_<k>/` with its
//! own frames and summary, and a table of the runs — which held, with the figures that say so —
//! in the study's `summary.json` and `study.csv`. Every run's case is validated before the first
//! one starts, so a bad value is reported with exit status 2 and nothing written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{execute_case, memory, Outcome, RunOptions};
use crate::case::schema::StudySection;
use crate::case::{load_study_run, CaseFile, Override, ProblemSettings, Settings};
use crate::error::{exit_status, InputError};
use crate::io::atomic::write_atomic;
use crate::io::lock::OutputLock;
use crate::io::summary::Metrics;
use crate::io::table::write_table;
use crate::progress::Progress;

/// The smallest distance between interacting particles over `h` below which a dynamics run
/// counts as clumped.
pub const HELD_MIN_SPACING_RATIO: f64 = 0.5;

/// The relative energy drift above which a dynamics run counts as not held.
pub const HELD_ENERGY_DRIFT: f64 = 0.01;

/// One run of a parameter study.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct StudyRun {
    /// The value of `study.key`.
    pub value: toml::Value,
    /// Its output folder, relative to the study's.
    pub directory: String,
    /// The run finished (it reached its end).
    pub completed: bool,
    /// Dynamics: completed, `min_spacing_ratio ≥ 0.5`, `energy_drift_rel ≤ 1 %` and no geometry
    /// mismatch warning; other problems: completed.
    pub held: bool,
    /// Why the run stopped, when it did not complete.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The run's figures, with `error_<metric>` for every `[study.reference]` entry.
    pub metrics: Metrics,
}

/// The study's `summary.json`.
#[derive(Clone, Debug, Serialize, PartialEq)]
struct StudySummary<'a> {
    program: &'static str,
    version: &'static str,
    case: &'a str,
    problem: &'static str,
    key: &'a str,
    reference: &'a BTreeMap<String, f64>,
    runs: &'a [StudyRun],
}

/// `study.key` and `study.values` of a parameter study, checked.
fn key_and_values(study: &StudySection) -> Result<Option<(&str, &[toml::Value])>, InputError> {
    let (key, values) = match (&study.key, &study.values) {
        (None, None) => return Ok(None),
        (Some(key), Some(values)) => (key.trim(), values.as_slice()),
        (Some(_), None) => {
            return Err(InputError::key(
                "study.values",
                "is required with study.key",
            ))
        }
        (None, Some(_)) => {
            return Err(InputError::key(
                "study.key",
                "is required with study.values",
            ))
        }
    };
    if study.spacings.is_some() {
        return Err(InputError::key(
            "study",
            "takes spacings (a spatial study) or key and values (a parameter study), not both",
        ));
    }
    if key.is_empty() || key.starts_with("study") || key.split('.').any(|p| p.trim().is_empty()) {
        return Err(InputError::key(
            "study.key",
            format!("{key:?} must be a dotted key of the case, such as dynamics.uniform_pressure"),
        ));
    }
    if values.is_empty() {
        return Err(InputError::key(
            "study.values",
            "is empty; list at least one value",
        ));
    }
    if let Some((metric, value)) = study
        .reference
        .iter()
        .find(|(_, v)| !v.is_finite() || **v == 0.0)
    {
        return Err(InputError::key(
            &format!("study.reference.{metric}"),
            format!("must be finite and non-zero, got {value}"),
        ));
    }
    Ok(Some((key, values)))
}

/// Runs the parameter study of `case` (loaded from `options.case`), or `None` when its
/// `[study]` is not one.
pub fn execute(options: &RunOptions, case: &CaseFile) -> Option<anyhow::Result<Outcome>> {
    let study = case.study.as_ref()?;
    match key_and_values(study) {
        Ok(None) => None,
        Ok(Some((key, values))) => Some(run_study(options, case, study, key, values)),
        Err(e) => Some(Err(e.into())),
    }
}

fn run_study(
    options: &RunOptions,
    case: &CaseFile,
    study: &StudySection,
    key: &str,
    values: &[toml::Value],
) -> anyhow::Result<Outcome> {
    if options.restart.is_some() {
        return Err(InputError::file(
            &options.case,
            "--restart continues one run; restart a run of the study from its run_<k>/ folder",
        )
        .into());
    }
    let top = Settings::from_case(case, &options.case)?;
    let directory = options.out.clone().unwrap_or_else(|| top.output.clone());
    // Every run's case, validated before anything is written.
    let runs = values
        .iter()
        .enumerate()
        .map(|(k, value)| {
            let set = Override {
                key: key.to_string(),
                value: value.clone(),
            };
            let run_case = load_study_run(&options.case, &options.overrides, &set)?;
            let mut settings = Settings::from_case(&run_case, &options.case).map_err(|e| {
                InputError::key(
                    &format!("study.values[{k}]"),
                    format!("{key} = {value}: {}", e.message),
                )
            })?;
            settings.factor_memory = memory::factor_limit(options.max_memory);
            Ok((run_case, settings))
        })
        .collect::<Result<Vec<_>, InputError>>()?;
    let _lock = options
        .write
        .then(|| OutputLock::acquire(&directory, true))
        .transpose()?;
    let mut rows = Vec::with_capacity(runs.len());
    let mut first = None;
    let progress = Progress::new(0, options.verbosity);
    let count = runs.len();
    for (k, ((run_case, mut settings), value)) in runs.into_iter().zip(values).enumerate() {
        progress.info(&format!("study run {}/{count}: {key} = {value}", k + 1));
        let folder = format!("run_{k}");
        settings.output = directory.join(&folder);
        let run_options = RunOptions {
            out: Some(settings.output.clone()),
            ..options.clone()
        };
        let outcome = execute_case(&run_case, &settings, &run_options);
        let row = match outcome {
            Ok(outcome) => {
                let metrics = with_reference_errors(&outcome.summary.metrics, &study.reference);
                let held = held(&settings, &metrics);
                first.get_or_insert(outcome);
                StudyRun {
                    value: value.clone(),
                    directory: folder,
                    completed: true,
                    held,
                    error: None,
                    metrics,
                }
            }
            // Bad input is the case's fault, whatever the value: stop the study.
            Err(e) if exit_status(&e) != 1 => return Err(e),
            Err(e) => StudyRun {
                value: value.clone(),
                directory: folder,
                completed: false,
                held: false,
                error: Some(format!("{e:#}")),
                metrics: Metrics::new(),
            },
        };
        rows.push(row);
    }
    if !options.write {
        return first.ok_or_else(|| anyhow::anyhow!("the study has no run"));
    }
    write_study(&directory, &top, key, study, &rows)?;
    for row in &rows {
        progress.info(&row_line(key, row));
    }
    progress.info(&format!(
        "wrote {} (summary.json and study.csv: one entry per run)",
        directory.display()
    ));
    let first = first.ok_or_else(|| {
        anyhow::anyhow!(
            "no run of the study completed; {} lists why",
            directory.join("summary.json").display()
        )
    })?;
    Ok(Outcome {
        summary: first.summary,
        directory: Some(directory),
    })
}

/// One line of the table printed at the end: the value, whether the run held, and why.
fn row_line(key: &str, row: &StudyRun) -> String {
    let figure = |name: &str| {
        row.metrics
            .get(name)
            .map_or_else(|| "-".to_string(), |v| format!("{name} {v:.3e}"))
    };
    match &row.error {
        Some(error) => format!("{key} = {}: stopped: {error}", row.value),
        None => format!(
            "{key} = {}: {}; {}, {}, {}",
            row.value,
            if row.held { "held" } else { "did not hold" },
            figure("min_spacing_ratio"),
            figure("energy_drift_rel"),
            figure("geometry_mismatch_max"),
        ),
    }
}

/// `metrics` with `error_<metric> = metric / reference − 1` for every reference it has.
fn with_reference_errors(metrics: &Metrics, reference: &BTreeMap<String, f64>) -> Metrics {
    let mut out = metrics.clone();
    for (name, r) in reference {
        if let Some(m) = metrics.get(name) {
            out.insert(format!("error_{name}"), m / r - 1.0);
        }
    }
    out
}

/// Whether a completed run held: for dynamics, the particles neither clumped nor broke the
/// energy balance and the integrated `F` follows the cloud.
fn held(settings: &Settings, metrics: &Metrics) -> bool {
    let ProblemSettings::Dynamics(_) = settings.problem else {
        return true;
    };
    let get = |name: &str| metrics.get(name).copied();
    get("min_spacing_ratio").is_some_and(|r| r >= HELD_MIN_SPACING_RATIO)
        && get("energy_drift_rel").is_some_and(|d| d <= HELD_ENERGY_DRIFT)
        && get("geometry_mismatch_max").is_none_or(|m| m <= nodal_dynamics::GEOMETRY_MISMATCH_LIMIT)
        && get("stencil_inverted").is_none()
}

/// The columns of `study.csv` besides the value: what says whether a run held.
const COLUMNS: [&str; 4] = [
    "min_spacing_ratio",
    "energy_drift_rel",
    "geometry_mismatch_max",
    "end_time",
];

/// Writes the study's `summary.json` and `study.csv` into `directory`.
fn write_study(
    directory: &Path,
    top: &Settings,
    key: &str,
    study: &StudySection,
    rows: &[StudyRun],
) -> anyhow::Result<()> {
    std::fs::create_dir_all(directory)
        .map_err(|e| anyhow::anyhow!("{}: cannot create: {e}", directory.display()))?;
    let summary = StudySummary {
        program: "nodal",
        version: env!("CARGO_PKG_VERSION"),
        case: &top.name,
        problem: top.problem.name(),
        key,
        reference: &study.reference,
        runs: rows,
    };
    let path: PathBuf = directory.join("summary.json");
    write_atomic(&path, serde_json::to_string_pretty(&summary)?.as_bytes())
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))?;
    let errors: Vec<String> = study
        .reference
        .keys()
        .map(|m| format!("error_{m}"))
        .collect();
    let mut header = vec![key.to_string(), "completed".into(), "held".into()];
    header.extend(COLUMNS.iter().map(|c| c.to_string()));
    header.extend(errors.iter().cloned());
    let table: Vec<Vec<f64>> = rows
        .iter()
        .map(|row| {
            let mut line = vec![
                row.value
                    .as_float()
                    .or(row.value.as_integer().map(|i| i as f64))
                    .unwrap_or(f64::NAN),
                f64::from(u8::from(row.completed)),
                f64::from(u8::from(row.held)),
            ];
            line.extend(
                COLUMNS
                    .iter()
                    .map(|c| c.to_string())
                    .chain(errors.iter().cloned())
                    .map(|c| row.metrics.get(&c).copied().unwrap_or(f64::NAN)),
            );
            line
        })
        .collect();
    write_table(&directory.join("study.csv"), &header, &table)
}
