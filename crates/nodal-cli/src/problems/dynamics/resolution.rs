//! The resolution check of a dynamics run: how many particles its thinnest free section has
//! across, with a warning where bending there would be measurably wrong.

use nodal_core::geometry::thinnest_section;
use nodal_core::operator::GradientKind;

use super::RunCloud;
use crate::case::schema::{ConditionKind, VolumesName};
use crate::case::settings_dynamics::DynamicsSettings;
use crate::progress::Progress;

/// What the clamped plate (`cases/oscillating_plate_linear.toml`) measured for one
/// discretisation: the error of its first bending period against thin-plate theory by
/// particles across its thickness (total Lagrangian, docs/validation.md), and below how many
/// across a run warns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BendingGuidance {
    /// The discretisation, as the warning names it.
    pub label: &'static str,
    /// `(particles across, period error %)`, by increasing particles across.
    pub period_error: &'static [(f64, f64)],
    /// Below this many particles across a section, a run warns.
    pub few_across: f64,
}

/// Corrected RSPH1 (and the gradients not measured apart, MLS1 within a point of it at 5
/// across).
const LINEAR: BendingGuidance = BendingGuidance {
    label: "linearly consistent gradients (corrected RSPH1)",
    period_error: &[
        (3.0, 50.7),
        (4.0, 26.3),
        (5.0, 16.5),
        (8.0, 6.6),
        (10.0, 4.4),
        (15.0, 2.2),
        (30.0, 0.8),
    ],
    few_across: 8.0,
};

/// Corrected MLS2, quadratically consistent before the correction.
const QUADRATIC: BendingGuidance = BendingGuidance {
    label: "corrected MLS2",
    period_error: &[
        (3.0, 9.9),
        (4.0, -1.2),
        (5.0, 3.6),
        (6.0, 2.5),
        (8.0, 1.6),
        (10.0, 1.1),
        (15.0, 0.7),
        (30.0, 0.4),
    ],
    few_across: 4.0,
};

/// Partition-of-unity volumes with their dual gradient.
const PARTITION_OF_UNITY: BendingGuidance = BendingGuidance {
    label: "partition-of-unity volumes and their gradient",
    period_error: &[(4.0, -0.9), (5.0, -1.2), (10.0, 0.1), (15.0, 0.5)],
    few_across: 4.0,
};

/// The measured guidance of a case's gradient and volumes.
pub fn bending_guidance(gradient: GradientKind, volumes: VolumesName) -> BendingGuidance {
    match (gradient, volumes) {
        (GradientKind::Mls2, _) => QUADRATIC,
        (GradientKind::Volume, VolumesName::Integrated) => PARTITION_OF_UNITY,
        _ => LINEAR,
    }
}

/// The particles across the thinnest section of the body that no velocity condition holds
/// (`T / h`, from the chords of the domain's signed distance through the particles next to its
/// boundary), said before the run and warned about below the `few_across` of the case's
/// [`BendingGuidance`]; `None` for a cloud without a bounded domain or with every particle held.
pub fn thinnest_free_section<const D: usize>(
    on: &RunCloud<'_, D>,
    dynamics: &DynamicsSettings,
    guidance: &BendingGuidance,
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
    let table: Vec<String> = guidance
        .period_error
        .iter()
        .map(|(n, e)| format!("{e:+} % at {n} across"))
        .collect();
    let said = format!(
        "the thinnest free section is {:.3e} thick, {across:.1} particles across, near ({})",
        section.thickness,
        at.join(", ")
    );
    let few = guidance.few_across;
    // Each end of a chord stops within `tolerance` of the surface: a section is thinner than
    // `n` across only when it is so with both ends moved out by it.
    let padded = section.thickness + 2.0 * tolerance;
    // MLS2 needs three particles across (its fit is singular on two).
    let quadratic = if guidance == &LINEAR && padded >= 3.0 * h {
        let five = QUADRATIC.period_error.iter().find(|(n, _)| *n == 5.0);
        format!(
            "; operators.gradient = \"mls2\" bends right with fewer ({:+} % at 5 across)",
            five.map_or(f64::NAN, |(_, e)| *e)
        )
    } else {
        String::new()
    };
    if padded < few * h {
        progress.warn(&format!(
            "{said}: where a section this thin bends, the cloud gets its stiffness wrong — with \
             {}, the first period of a clamped plate is {} (docs/validation.md); \
             cloud.spacing = {:.3e} puts {few} across{quadratic}",
            guidance.label,
            table.join(", "),
            section.thickness / few
        ));
    } else {
        progress.info(&said);
    }
    Some(across)
}
