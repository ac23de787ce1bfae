//! The memory a case needs, bounded from below before its clouds are built, against what the
//! machine has (`MemAvailable` of `/proc/meminfo`) and `--max-memory`: a case that cannot fit
//! is refused with a message (exit 2) instead of being killed by the allocator mid-run.
//!
//! The bound counts the neighbour pairs, `N (ω_D (H/h)^D − 1)` per run (`ω_D` the volume of the
//! unit ball), at a measured number of bytes per pair. The factors of the direct solvers and of
//! the exact correction, which often dominate in 3D, are checked later against
//! [`factor_limit`], by their symbolic analysis before they are allocated.

use crate::case::{ProblemSettings, Settings};
use crate::error::{bytes, InputError};

/// Bytes per neighbour pair of the neighbour lists alone (problem `"cloud"`): measured 14.5 on
/// `cloud_box_3d` at `h = 0.02` (57 131 nodes, 3.57e6 pairs, 52 MB peak).
const CLOUD_BYTES_PER_PAIR: f64 = 14.0;

/// Bytes per pair once the operators are built (gradient, volumes, no correction): measured 71
/// on `operators_square` at `h = 0.002` (251 001 nodes, 5.07e6 pairs, 360 MB peak).
const OPERATOR_BYTES_PER_PAIR: f64 = 70.0;

/// The bytes a case needs at least for runs of `nodes[k]` nodes, in dimension `D`.
pub fn lower_bound<const D: usize>(settings: &Settings, nodes: &[f64]) -> f64 {
    let unit_ball = if D == 2 {
        std::f64::consts::PI
    } else {
        4.0 / 3.0 * std::f64::consts::PI
    };
    let neighbours = (unit_ball * settings.support_ratio.powi(D as i32) - 1.0).max(1.0);
    let per_pair = match settings.problem {
        ProblemSettings::Cloud => CLOUD_BYTES_PER_PAIR,
        _ => OPERATOR_BYTES_PER_PAIR,
    };
    nodes.iter().map(|n| n * neighbours * per_pair).sum()
}

/// Refuses `needed` bytes when they exceed `--max-memory` or the machine's available memory;
/// `key` names what sets the size (`cloud.spacing`, `study.spacings`, `cloud.file`).
pub fn check(needed: f64, max_memory: Option<u64>, key: &str) -> Result<(), InputError> {
    let (limit, what, advice) = match (max_memory, available()) {
        (Some(m), _) => (m as f64, "--max-memory", "raise --max-memory"),
        (None, Some(a)) => (
            a as f64,
            "the memory available on this machine",
            "set --max-memory if the machine has more",
        ),
        (None, None) => return Ok(()),
    };
    if needed <= limit {
        return Ok(());
    }
    Err(InputError::key(
        key,
        format!(
            "the run needs at least {} (its neighbour pairs alone), more than {what} ({}): \
             use a larger spacing, or {advice}",
            bytes(needed),
            bytes(limit)
        ),
    ))
}

/// The most memory a direct factor may take: `--max-memory`, else the machine's available
/// memory when the run starts; `None` when neither is known.
pub fn factor_limit(max_memory: Option<u64>) -> Option<u64> {
    max_memory.or_else(available)
}

/// `MemAvailable` of `/proc/meminfo`, in bytes (Linux; `None` elsewhere).
fn available() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// `--max-memory`: a number of bytes with an optional unit `K`, `M`, `G` or `T` (powers of 1024).
///
/// # Errors
/// A message for clap when the text is not such a size.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let text = text.trim();
    let (number, scale) = match text.char_indices().last() {
        Some((at, unit)) if unit.is_ascii_alphabetic() => {
            let power = match unit.to_ascii_uppercase() {
                'K' => 1,
                'M' => 2,
                'G' => 3,
                'T' => 4,
                _ => {
                    return Err(format!(
                        "unknown unit {unit:?} in {text:?}: use K, M, G or T"
                    ))
                }
            };
            (&text[..at], 1024f64.powi(power))
        }
        _ => (text, 1.0),
    };
    match number.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok((x * scale) as u64),
        _ => Err(format!(
            "{text:?} is not a size such as 8G, 512M or 1000000"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_with_their_units() {
        assert_eq!(parse_size("1000"), Ok(1000));
        assert_eq!(parse_size("8G"), Ok(8 << 30));
        assert_eq!(parse_size("1.5k"), Ok(1536));
        assert!(parse_size("8X").is_err());
        assert!(parse_size("-1G").is_err());
        assert_eq!(bytes(3.0 * 1024.0 * 1024.0 * 1024.0), "3.0 GiB");
    }

    #[test]
    fn a_need_above_the_limit_is_refused_naming_the_key() {
        assert!(check(1e6, Some(2_000_000), "cloud.spacing").is_ok());
        let e = check(3e9, Some(1 << 30), "cloud.spacing").unwrap_err();
        assert!(
            e.message
                .starts_with("cloud.spacing: the run needs at least 2.8 GiB"),
            "{e}"
        );
        assert!(e.message.contains("--max-memory (1.0 GiB)"), "{e}");
    }
}
