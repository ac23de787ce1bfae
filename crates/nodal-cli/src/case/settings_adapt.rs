//! `[adapt]`, validated: the parameters of the uniform-pressure flow
//! ([`nodal_core::adapt::AdaptSpec`]), checked by the library and reported under their key.

use nodal_core::adapt::{AdaptError, AdaptSpec};

use super::schema::{CaseFile, Problem};
use crate::error::InputError;

/// The validated `[adapt]` section, `None` when the case has none.
///
/// # Errors
/// A key out of range (named `adapt.<key>`), `[adapt]` in a problem that builds no operators
/// (`"cloud"`), or with `cloud.grading` (the adapted cloud is written without its
/// local spacings, so it could not be read back as the same cloud).
pub fn adapt_settings(case: &CaseFile) -> Result<Option<AdaptSpec>, InputError> {
    let Some(section) = &case.adapt else {
        return Ok(None);
    };
    if matches!(case.case.problem, Problem::Cloud) {
        return Err(InputError::key(
            "adapt",
            format!(
                "is available for the problems \"operators\", \"diffusion\", \"elasticity\" and \"dynamics\", not {:?}",
                case.case.problem.name()
            ),
        ));
    }
    if case.cloud.grading.is_some() {
        return Err(InputError::key(
            "adapt",
            "is not available with cloud.grading (the adapted cloud would lose its local spacings)",
        ));
    }
    let iterations = usize::try_from(section.iterations)
        .ok()
        .filter(|n| (1..=1_000_000).contains(n))
        .ok_or_else(|| {
            InputError::key(
                "adapt.iterations",
                format!("must be between 1 and 1000000, got {}", section.iterations),
            )
        })?;
    let spec = AdaptSpec {
        step: section.step,
        iterations,
        target: section.target,
        max_move: section.max_move,
        margin: section.margin,
    };
    spec.validate().map_err(|e| match e {
        AdaptError::InvalidParameter {
            parameter,
            value,
            allowed,
        } => InputError::key(
            &format!("adapt.{parameter}"),
            format!("{value} is out of range: {allowed}"),
        ),
        other => InputError::key("adapt", other),
    })?;
    Ok(Some(spec))
}
