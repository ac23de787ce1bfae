//! `summary.json`: the figures of a run, for people and for scripts.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::atomic::write_atomic;

/// Named numbers, sorted by name.
pub type Metrics = BTreeMap<String, f64>;

/// The results of a study: the spacings, one array per metric, and `rate_<metric>`, the
/// least-squares slope of `ln metric` against `ln h`, for every metric positive on all runs.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Study {
    /// The spacings `h`, one per run.
    pub spacings: Vec<f64>,
    /// `<metric>: [value per run]` and `rate_<metric>: slope`.
    #[serde(flatten)]
    pub columns: BTreeMap<String, serde_json::Value>,
}

/// The first metric that is not finite, said as "metric `error_max_rel` is NaN".
pub fn first_non_finite_metric(metrics: &Metrics) -> Option<String> {
    metrics
        .iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(name, v)| format!("metric `{name}` is {v}"))
}

/// The content of `summary.json`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Summary {
    /// Always `"nodal"`.
    pub program: &'static str,
    /// Version of the program.
    pub version: &'static str,
    /// `case.name`.
    pub case: String,
    /// `case.description`, if any.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// `case.problem`.
    pub problem: String,
    /// `case.dimension`.
    pub dimension: usize,
    /// Node count (of the finest run in a study).
    pub nodes: usize,
    /// Spacing `h` of the run (the finest in a study).
    pub spacing: f64,
    /// Threads used.
    pub threads: usize,
    /// Figures of the run (the finest in a study).
    pub metrics: Metrics,
    /// Present when a study ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub study: Option<Study>,
    /// Wall-clock seconds per stage (summed over the runs of a study), and `total`.
    pub timings: Metrics,
}

impl Summary {
    /// Writes `summary.json` atomically.
    ///
    /// # Errors
    /// A metric that is not finite (nothing is written), or the write's.
    pub fn write(&self, path: &Path) -> anyhow::Result<()> {
        if let Some(what) = first_non_finite_metric(&self.metrics) {
            anyhow::bail!("{}: not written: {what}", path.display());
        }
        let text = serde_json::to_string_pretty(self)?;
        write_atomic(path, text.as_bytes())
            .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
    }
}

/// Least-squares slope of `ln y` against `ln x` (`None` with fewer than two distinct `x` or any
/// non-positive value).
pub fn log_log_slope(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 || x.iter().chain(y).any(|v| !(v.is_finite() && *v > 0.0))
    {
        return None;
    }
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxx: f64 = lx.iter().map(|a| (a - mx).powi(2)).sum();
    if sxx <= 1e-24 {
        return None;
    }
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    Some(sxy / sxx)
}

/// The metrics a study also extrapolates to `h → 0` ([`richardson`]): the stress-intensity
/// factors, whose error falls like a power of `h` with an order that the crack tip sets.
const EXTRAPOLATED: [&str; 2] = ["sif", "sif_normalized"];

/// Richardson extrapolation of the last three values `y_1, y_2, y_3` of a study whose spacings
/// fall by a constant ratio `r = h_1/h_2 = h_2/h_3 > 1`, assuming `y_h = y_0 + c h^p`: the
/// observed order `p = ln((y_1 − y_2)/(y_2 − y_3)) / ln r` and the limit
/// `y_0 = y_3 − (y_2 − y_3)/(r^p − 1)`; `(y_0, p)`. `None` with fewer than three runs, unequal
/// ratios, or differences that change sign or do not shrink (`p ≤ 0`): then the runs are not
/// in the asymptotic range and no limit is claimed.
pub fn richardson(spacings: &[f64], values: &[f64]) -> Option<(f64, f64)> {
    let n = spacings.len();
    if n < 3 || values.len() != n || values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (h, y) = (&spacings[n - 3..], &values[n - 3..]);
    let r = h[0] / h[1];
    if !(r > 1.0 && ((h[1] / h[2]) / r - 1.0).abs() < 1e-9) {
        return None;
    }
    let (d1, d2) = (y[0] - y[1], y[1] - y[2]);
    if d1 * d2 <= 0.0 {
        return None;
    }
    let p = (d1 / d2).ln() / r.ln();
    (p > 0.0).then(|| (y[2] - d2 / (r.powf(p) - 1.0), p))
}

impl Study {
    /// Assembles a study from the spacings and each run's metrics (same keys on every run), with
    /// `extrapolated_<metric>` and `order_<metric>` by [`richardson`] for the stress-intensity
    /// factors when the last three runs allow it.
    pub fn from_runs(spacings: &[f64], runs: &[Metrics]) -> Self {
        let mut columns = BTreeMap::new();
        if let Some(first) = runs.first() {
            for name in first.keys() {
                let values: Vec<f64> = runs
                    .iter()
                    .map(|m| m.get(name).copied().unwrap_or(f64::NAN))
                    .collect();
                if let Some(rate) = log_log_slope(spacings, &values) {
                    columns.insert(format!("rate_{name}"), serde_json::json!(rate));
                }
                let limit = EXTRAPOLATED
                    .contains(&name.as_str())
                    .then(|| richardson(spacings, &values))
                    .flatten();
                if let Some((limit, order)) = limit {
                    columns.insert(format!("extrapolated_{name}"), serde_json::json!(limit));
                    columns.insert(format!("order_{name}"), serde_json::json!(order));
                }
                columns.insert(name.clone(), serde_json::json!(values));
            }
        }
        Self {
            spacings: spacings.to_vec(),
            columns,
        }
    }
}

/// The error measures a convergence plot shows, with their legend label, in order.
const PLOTTED: [(&str, &str); 3] = [
    ("error_l2_rel", "L2 error"),
    ("error_h1_rel", "H1 error"),
    ("compat_error_l2", "‖∇*1‖ L2"),
];

/// What `convergence.png` shows: the y-axis label and the curves.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergencePlot {
    /// `"relative error"` or `"compatibility defect"`.
    pub y_label: &'static str,
    /// The curves, in the order of `PLOTTED`.
    pub series: Vec<crate::io::plot::ConvergenceSeries>,
}

impl Study {
    /// The curves of `convergence.png`: the errors (`error_l2_rel`, `error_h1_rel`) present in
    /// the study, or else the compatibility defect, with their fitted slopes; `None` when the
    /// study has none.
    pub fn convergence_plot(&self) -> Option<ConvergencePlot> {
        let has_errors = self.columns.contains_key("error_l2_rel");
        let series: Vec<_> = PLOTTED
            .iter()
            .filter(|(name, _)| !has_errors || name.starts_with("error"))
            .filter_map(|(name, label)| {
                let values = self.columns.get(*name)?.as_array()?;
                Some(crate::io::plot::ConvergenceSeries {
                    label: label.to_string(),
                    spacing: self.spacings.clone(),
                    error: values
                        .iter()
                        .map(|v| v.as_f64().unwrap_or(f64::NAN))
                        .collect(),
                    slope: self.columns.get(&format!("rate_{name}"))?.as_f64(),
                })
            })
            .collect();
        (!series.is_empty()).then_some(ConvergencePlot {
            y_label: if has_errors {
                "relative error"
            } else {
                "compatibility defect"
            },
            series,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn richardson_recovers_the_limit_and_order_of_a_power_law() {
        let h = [0.04, 0.02, 0.01, 0.005];
        let y: Vec<f64> = h.iter().map(|h: &f64| 1.0245 + 3.0 * h.powf(1.2)).collect();
        let (limit, order) = richardson(&h, &y).unwrap();
        assert!((limit - 1.0245).abs() < 1e-12 && (order - 1.2).abs() < 1e-12);
        // Not monotone, unequal ratios, too few runs: no limit claimed.
        assert_eq!(richardson(&h[1..], &[1.1, 1.0, 1.05]), None);
        assert_eq!(richardson(&[0.04, 0.02, 0.005], &[1.3, 1.1, 1.05]), None);
        assert_eq!(richardson(&h[2..], &y[2..]), None);
        let study = Study::from_runs(
            &h,
            &y.iter()
                .map(|&k| Metrics::from([("sif_normalized".to_string(), k)]))
                .collect::<Vec<_>>(),
        );
        let limit = study.columns["extrapolated_sif_normalized"]
            .as_f64()
            .unwrap();
        assert!((limit - 1.0245).abs() < 1e-12);
        assert!(study.columns.contains_key("order_sif_normalized"));
    }

    #[test]
    fn slope_of_a_power_law_is_its_exponent() {
        let h = [0.1, 0.05, 0.025, 0.0125];
        let y: Vec<f64> = h.iter().map(|h: &f64| 3.0 * h.powf(1.77)).collect();
        assert!((log_log_slope(&h, &y).unwrap() - 1.77).abs() < 1e-12);
        assert_eq!(log_log_slope(&h[..1], &y[..1]), None);
        assert_eq!(log_log_slope(&[0.1, 0.1], &[1.0, 2.0]), None);
        assert_eq!(log_log_slope(&[0.1, 0.05], &[0.0, 2.0]), None);
    }

    #[test]
    fn study_has_columns_and_rates() {
        let runs: Vec<Metrics> = [100.0, 400.0]
            .iter()
            .map(|n| Metrics::from([("nodes".to_string(), *n), ("zero".to_string(), 0.0)]))
            .collect();
        let s = Study::from_runs(&[0.1, 0.05], &runs);
        let rate = s.columns["rate_nodes"].as_f64().unwrap();
        assert!((rate + 2.0).abs() < 1e-12);
        assert!(!s.columns.contains_key("rate_zero"));
        assert_eq!(s.columns["nodes"], serde_json::json!([100.0, 400.0]));
    }
}
