//! Validated `[[cracks]]` and `[elasticity.sif]`: 2D points checked, radii ordered, every error
//! naming its key.

use nodal_core::geometry::Crack;
use nodal_core::Point;

use super::schema::{BoundaryName, CaseFile, EmbeddedBoundaryName, SifSection, VolumesName};
use crate::error::InputError;

/// Validated `[elasticity.sif]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SifSettings {
    /// The crack tip.
    pub tip: Point<2>,
    /// The crack direction at the tip (not normalised).
    pub direction: Point<2>,
    /// `(r_in, r_out)` of θ.
    pub radii: (f64, f64),
    /// The normaliser of `sif_normalized`.
    pub reference: Option<f64>,
}

/// A finite 2D point from `key = [x, y]`.
fn point2(key: &str, v: &[f64]) -> Result<Point<2>, InputError> {
    match v {
        [x, y] if x.is_finite() && y.is_finite() => Ok(Point::from([*x, *y])),
        _ => Err(InputError::key(
            key,
            format!("must be two finite numbers [x, y], got {v:?}"),
        )),
    }
}

/// The cracks of `case`: 2D only, each of non-zero length; an embedded cloud needs the boundary
/// terms at nodes (boundary points do not see the crack faces).
///
/// # Errors
/// [`InputError`] naming `cracks[k].start`, `cracks[k].end`, `cracks` or
/// `operators.embedded_boundary`.
pub fn cracks(case: &CaseFile) -> Result<Vec<Crack>, InputError> {
    if case.cracks.is_empty() {
        return Ok(Vec::new());
    }
    if case.case.dimension != 2 {
        return Err(InputError::key("cracks", "cracks are supported in 2D only"));
    }
    // Partition-of-unity volumes carry their boundary terms at nodes whatever the model.
    if case.cloud.boundary == BoundaryName::Embedded
        && case.operators.embedded_boundary == EmbeddedBoundaryName::Points
        && case.operators.volumes != VolumesName::Integrated
    {
        return Err(InputError::key(
            "operators.embedded_boundary",
            "must be \"nodes\" with [[cracks]] on an embedded cloud (boundary points do not see the crack faces)",
        ));
    }
    case.cracks
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let start = point2(&format!("cracks[{k}].start"), &c.start)?;
            let end = point2(&format!("cracks[{k}].end"), &c.end)?;
            let crack = Crack::new(start, end);
            if crack.is_degenerate() {
                return Err(InputError::key(
                    &format!("cracks[{k}].end"),
                    format!("must differ from cracks[{k}].start"),
                ));
            }
            Ok(crack)
        })
        .collect()
}

/// Validates `[elasticity.sif]` for a case of `dimension`.
///
/// # Errors
/// [`InputError`] naming `elasticity.sif` or its keys.
pub fn sif_settings(s: &SifSection, dimension: usize) -> Result<SifSettings, InputError> {
    if dimension != 2 {
        return Err(InputError::key(
            "elasticity.sif",
            "the stress-intensity factor is computed in 2D only",
        ));
    }
    let tip = point2("elasticity.sif.tip", &s.tip)?;
    let direction = point2("elasticity.sif.direction", &s.direction)?;
    if direction.norm() == 0.0 {
        return Err(InputError::key(
            "elasticity.sif.direction",
            "must be a non-zero vector (the crack direction, pointing ahead of the tip)",
        ));
    }
    let radii = match s.radii[..] {
        [inner, outer] if inner >= 0.0 && outer.is_finite() && outer > inner => (inner, outer),
        _ => {
            return Err(InputError::key(
                "elasticity.sif.radii",
                format!(
                    "must be [r_in, r_out] with 0 ≤ r_in < r_out, got {:?}",
                    s.radii
                ),
            ))
        }
    };
    if let Some(r) = s.reference {
        if !(r.is_finite() && r > 0.0) {
            return Err(InputError::key(
                "elasticity.sif.reference",
                format!("must be positive and finite, got {r}"),
            ));
        }
    }
    Ok(SifSettings {
        tip,
        direction,
        radii,
        reference: s.reference,
    })
}
