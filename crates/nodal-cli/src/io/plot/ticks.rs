//! Axis ticks and their labels: log axes (decades, 1-2-5, …) for the convergence plot and linear
//! axes with a common power of ten (`×10⁻³` in the axis name) for frames and energies.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};

/// Whether `v` is finite and above zero.
pub(crate) fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// Range of positive `values` widened by a margin in log space (at least 0.2 decade wide);
/// `0.1..1` without values.
pub(crate) fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.1, 1.0);
    }
    let (mut a, mut b) = (lo.log10(), hi.log10());
    if b - a < 0.2 {
        let mid = 0.5 * (a + b);
        a = mid - 0.1;
        b = mid + 0.1;
    }
    let pad = 0.07 * (b - a);
    (10f64.powf(a - pad), 10f64.powf(b + pad))
}

/// Values `m·10^e` in `[lo, hi]` for each mantissa `m` and every `step`-th exponent `e`.
fn ticks_with(lo: f64, hi: f64, mantissas: &[f64], step: i32) -> Vec<f64> {
    let first = lo.log10().floor() as i32 - 1;
    let last = hi.log10().ceil() as i32 + 1;
    let mut out = Vec::new();
    for e in (first..=last).filter(|e| e.rem_euclid(step) == 0) {
        for m in mantissas {
            let v = m * 10f64.powi(e);
            if v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9) {
                out.push(v);
            }
        }
    }
    out
}

/// Major (labelled) and minor tick values of a log axis over `[lo, hi]`: the coarsest of
/// decades, 1-2-5, 1…9 and halves that gives at least three labels, and the next finer set.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let ones = [1.0];
    let one_two_five = [1.0, 2.0, 5.0];
    let digits: Vec<f64> = (1..=9).map(f64::from).collect();
    let halves: Vec<f64> = (2..=19).map(|k| f64::from(k) * 0.5).collect();
    let tenths: Vec<f64> = (10..=99).map(|k| f64::from(k) * 0.1).collect();
    let decades = (hi / lo).log10();
    if decades > 7.0 {
        let step = (decades / 6.0).ceil() as i32;
        return (
            ticks_with(lo, hi, &ones, step),
            ticks_with(lo, hi, &ones, 1),
        );
    }
    let levels: [&[f64]; 5] = [&ones, &one_two_five, &digits, &halves, &tenths];
    for (i, level) in levels.iter().enumerate() {
        let major = ticks_with(lo, hi, level, 1);
        if major.len() >= 3 || i + 1 == levels.len() {
            let minor = match levels.get(i + 1) {
                // Decades get 2…9 as minor lines, not 1-2-5.
                Some(_) if i == 0 => ticks_with(lo, hi, &digits, 1),
                Some(finer) => ticks_with(lo, hi, finer, 1),
                None => Vec::new(),
            };
            return (major, minor);
        }
    }
    unreachable!("the last level always returns")
}

/// `v` rounded to three significant digits as (mantissa text without trailing zeros, exponent).
fn mantissa_exponent(v: f64) -> (String, i32) {
    let s = format!("{v:.2e}");
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let m = if m.contains('.') {
        m.trim_end_matches('0').trim_end_matches('.')
    } else {
        m
    };
    (m.to_string(), e.parse().unwrap_or(0))
}

pub(crate) fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// Whether an axis with these labelled ticks reads better in decimals than in powers of ten.
pub(crate) fn decimal_axis(ticks: &[f64]) -> bool {
    ticks.iter().all(|&v| (1e-3..1e4).contains(&v))
}

/// Tick label: `0.025` on a decimal axis, else `10⁻⁴` or `2.5×10⁻⁴`.
pub(crate) fn tick_label(v: f64, decimal: bool) -> String {
    if !positive(v) {
        return format!("{v}");
    }
    let (m, e) = mantissa_exponent(v);
    if decimal {
        let after_point = m.split_once('.').map_or(0, |(_, f)| f.len() as i32);
        let decimals = (after_point - e).max(0) as usize;
        let rounded: f64 = format!("{m}e{e}").parse().unwrap_or(v);
        format!("{rounded:.decimals$}")
    } else if m == "1" {
        format!("10{}", superscript(e))
    } else {
        format!("{m}×10{}", superscript(e))
    }
}

/// Labelled ticks of a linear axis over `[lo, hi]`: multiples of a step of 1, 2 or 5 times a
/// power of ten, about `target` of them (at least two on a non-empty range), with the step.
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 1.0);
    }
    let rough = span / target.max(1) as f64;
    let power = 10f64.powf((rough.log10() + 1e-9).floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&s| s >= rough)
        .unwrap_or(10.0 * power);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let ticks = (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < 1e-12 * step {
                0.0
            } else {
                v
            }
        })
        .collect();
    (ticks, step)
}

/// The power of ten an axis reaching `max_abs` is labelled in: 0 for values from 0.01 to
/// 10 000, else the exponent of `max_abs` (so the labels read 0 … 9.9).
pub(crate) fn axis_exponent(max_abs: f64) -> i32 {
    if !(max_abs.is_finite() && max_abs > 0.0) || (1e-2..1e4).contains(&max_abs) {
        0
    } else {
        max_abs.log10().floor() as i32
    }
}

/// ` (×10⁻³)` for the name of an axis labelled in units of `10^exponent`, empty for 0.
pub(crate) fn exponent_suffix(exponent: i32) -> String {
    if exponent == 0 {
        String::new()
    } else {
        format!(" (×10{})", superscript(exponent))
    }
}

/// Label of the linear tick `v` on an axis of tick `step` labelled in units of
/// `10^exponent`: as many decimals as the step needs, a minus sign (not a hyphen), `-0` shown
/// as `0`.
pub(crate) fn linear_label(v: f64, step: f64, exponent: i32) -> String {
    let scale = 10f64.powi(-exponent);
    let decimals = (-((step * scale).log10() + 1e-9).floor()).max(0.0) as usize;
    let text = format!("{:.decimals$}", v * scale);
    match text.strip_prefix('-') {
        Some(digits) if digits.chars().all(|c| c == '0' || c == '.') => digits.to_string(),
        Some(digits) => format!("−{digits}"),
        None => text,
    }
}

/// A linear axis over `[lo, hi]` labelled at `ticks` (no light lines), for charts that format
/// their own labels.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LinearAxis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl LinearAxis {
    /// The axis over `[lo, hi]` with about `target` round ticks; also their step.
    pub(crate) fn new(lo: f64, hi: f64, target: usize) -> (Self, f64) {
        let (ticks, step) = linear_ticks(lo, hi, target);
        (Self { lo, hi, ticks }, step)
    }
}

impl Ranged for LinearAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let span = self.hi - self.lo;
        if span == 0.0 || !span.is_finite() {
            return (limit.0 + limit.1) / 2;
        }
        let t = ((v - self.lo) / span).clamp(-1e3, 1e3);
        limit.0 + (f64::from(limit.1 - limit.0) * t).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_read_as_decimals_or_powers_of_ten() {
        assert_eq!(tick_label(0.025, true), "0.025");
        assert_eq!(tick_label(0.1, true), "0.1");
        assert_eq!(tick_label(2.0 * 10f64.powi(-2), true), "0.02");
        assert_eq!(tick_label(3.0 * 10f64.powi(-2), true), "0.03");
        assert_eq!(tick_label(200.0, true), "200");
        assert_eq!(tick_label(1e-4, false), "10⁻⁴");
        assert_eq!(tick_label(2.5e-7, false), "2.5×10⁻⁷");
        assert_eq!(tick_label(1e12, false), "10¹²");
        assert!(decimal_axis(&[0.01, 0.1, 1.0]));
        assert!(!decimal_axis(&[1e-4, 1e-3]));
    }

    #[test]
    fn log_ticks_give_at_least_three_labels() {
        for (lo, hi) in [
            (0.011, 0.11),
            (1e-9, 1e-2),
            (0.09, 0.11),
            (1e-30, 1e30),
            (3.0, 40.0),
        ] {
            let (major, minor) = log_ticks(lo, hi);
            assert!(major.len() >= 3, "{lo}..{hi}: {major:?}");
            assert!(major.len() <= 12, "{lo}..{hi}: {major:?}");
            for v in major.iter().chain(&minor) {
                assert!(*v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9));
            }
        }
        let (major, minor) = log_ticks(0.011, 0.11);
        assert_eq!(major.len(), 3); // 0.02, 0.05, 0.1
        assert_eq!(minor.len(), 9); // 0.02 … 0.09, 0.1
    }

    #[test]
    fn ranges_have_a_margin_and_a_default() {
        let (lo, hi) = log_range([0.01, 0.1].into_iter());
        assert!(lo < 0.01 && hi > 0.1);
        let (lo, hi) = log_range([0.5].into_iter());
        assert!(lo < 0.5 && hi > 0.5);
        assert_eq!(log_range(std::iter::empty()), (0.1, 1.0));
    }

    #[test]
    fn linear_ticks_are_round_and_inside() {
        let (ticks, step) = linear_ticks(-0.013, 0.118, 6);
        assert_eq!(step, 0.05);
        assert_eq!(ticks.len(), 3);
        for (t, want) in ticks.iter().zip([0.0, 0.05, 0.1]) {
            assert!((t - want).abs() < 1e-15, "{ticks:?}");
        }
        let (ticks, step) = linear_ticks(-0.013, 0.118, 14);
        assert_eq!(step, 0.01);
        assert_eq!(ticks.len(), 13);
        assert!(ticks.iter().all(|&t| (-0.013..=0.118).contains(&t)));
        let (ticks, step) = linear_ticks(0.0, 41_234.0, 5);
        assert_eq!(step, 10_000.0);
        assert_eq!(ticks, vec![0.0, 1e4, 2e4, 3e4, 4e4]);
        assert_eq!(linear_ticks(1.0, 1.0, 5).0, vec![1.0]);
    }

    #[test]
    fn linear_labels_share_a_power_of_ten() {
        assert_eq!(axis_exponent(0.5), 0);
        assert_eq!(axis_exponent(41_234.0), 4);
        assert_eq!(axis_exponent(3.2e-3), -3);
        assert_eq!(exponent_suffix(4), " (×10⁴)");
        assert_eq!(exponent_suffix(0), "");
        assert_eq!(linear_label(2e4, 1e4, 4), "2");
        assert_eq!(linear_label(2.5e4, 5e3, 4), "2.5");
        assert_eq!(linear_label(0.06, 0.02, 0), "0.06");
        assert_eq!(linear_label(-1e-17, 0.02, 0), "0.00");
        assert_eq!(linear_label(-0.04, 0.02, 0), "−0.04");
    }
}
