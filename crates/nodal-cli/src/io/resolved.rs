//! `case.resolved.toml`: the case as it ran, overrides applied, so a run can be repeated or
//! restarted from its output directory alone.

use std::path::Path;

use anyhow::Context;

use super::atomic::write_atomic;
use crate::case::CaseFile;

/// Writes `case.resolved.toml`: the case with overrides applied and the output directory.
pub fn write_resolved_case(case: &CaseFile, directory: &Path) -> anyhow::Result<()> {
    let mut resolved = case.clone();
    resolved.output.directory = Some(directory.to_path_buf());
    let resolved =
        toml::to_string_pretty(&resolved).context("cannot serialise the resolved case")?;
    let path = directory.join("case.resolved.toml");
    write_atomic(&path, resolved.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}
