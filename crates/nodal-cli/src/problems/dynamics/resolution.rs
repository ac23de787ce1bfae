//! The resolution check of a dynamics run: how many particles its thinnest free section has
//! across, with a warning where bending there would be measurably wrong.

use nodal_core::geometry::thinnest_section;

use super::RunCloud;
use crate::case::schema::ConditionKind;
use crate::case::settings_dynamics::DynamicsSettings;
use crate::progress::Progress;

/// Below this many particles across a section, a run warns.
pub const FEW_ACROSS: f64 = 8.0;

/// The first bending period of the clamped plate (`cases/oscillating_plate_linear.toml`)
/// against thin-plate theory, by particles across its thickness (corrected RSPH1, total
/// Lagrangian; docs/validation.md): `(across, error %)`.
const PLATE_PERIOD_ERROR: [(f64, f64); 4] = [(5.0, 16.3), (10.0, 4.3), (15.0, 2.1), (30.0, 0.2)];

/// The particles across the thinnest section of the body that no velocity condition holds
/// (`T / h`, from the chords of the domain's signed distance through the particles next to its
/// boundary), said before the run and warned about below [`FEW_ACROSS`]; `None` for a cloud
/// without a bounded domain or with every particle held.
pub fn thinnest_free_section<const D: usize>(
    on: &RunCloud<'_, D>,
    dynamics: &DynamicsSettings,
    progress: &Progress,
) -> Option<f64> {
    if !on.domain.bounding_box().is_finite() {
        return None;
    }
    let held = |i: usize| {
        dynamics.conditions.iter().any(|c| {
            c.kind == ConditionKind::Velocity
                && match &c.region {
                    None => true,
                    Some(name) => on
                        .region_nodes
                        .iter()
                        .any(|(r, flags)| r == name && flags[i] != 0),
                }
        })
    };
    let free: Vec<_> = (0..on.cloud.len())
        .filter(|&i| !held(i))
        .map(|i| on.cloud.points[i])
        .collect();
    let (h, tolerance) = (on.cloud.spacing, 1e-3 * on.cloud.spacing);
    let section = thinnest_section(on.domain, &free, h, tolerance)?;
    let across = section.thickness / h;
    let at: Vec<String> = section.at.iter().map(|v| format!("{v:.4}")).collect();
    let table: Vec<String> = PLATE_PERIOD_ERROR
        .iter()
        .map(|(n, e)| format!("+{e} % at {n} across"))
        .collect();
    let said = format!(
        "the thinnest free section is {:.3e} thick, {across:.1} particles across, near ({})",
        section.thickness,
        at.join(", ")
    );
    // Each end of a chord stops within `tolerance` of the surface: a section is thinner than
    // FEW_ACROSS only when it is so with both ends moved out by it.
    if section.thickness + 2.0 * tolerance < FEW_ACROSS * h {
        progress.warn(&format!(
            "{said}: where a section this thin bends, the cloud makes it too soft — the first \
             period of a clamped plate is {} (docs/validation.md); cloud.spacing = {:.3e} puts \
             {FEW_ACROSS} across",
            table.join(", "),
            section.thickness / FEW_ACROSS
        ));
    } else {
        progress.info(&said);
    }
    Some(across)
}
