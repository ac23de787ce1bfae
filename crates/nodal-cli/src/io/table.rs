//! CSV time series (`energy.csv`, `probes.csv`): a header row, then one row of numbers per
//! sample, written atomically.

use std::fmt::Write;
use std::path::Path;

use super::atomic::write_atomic;

/// Writes `header` and `rows` as CSV to `path` (numbers in Rust's shortest round-trip form).
pub fn write_table(path: &Path, header: &[String], rows: &[Vec<f64>]) -> anyhow::Result<()> {
    let mut text = header.join(",");
    text.push('\n');
    for row in rows {
        for (k, value) in row.iter().enumerate() {
            if k > 0 {
                text.push(',');
            }
            let _ = write!(text, "{value}");
        }
        text.push('\n');
    }
    write_atomic(path, text.as_bytes())
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
}
