//! Shape specifications of the case file → signed-distance shapes of `nodal-core`.

use nalgebra::{Rotation3, Unit, Vector3};
use nodal_core::geometry::{
    Ball, Cuboid, Cylinder, Difference, HalfSpace, Intersection, Polygon, Shape, Union,
};
use nodal_core::Point;

use super::schema::{RotationSpec, ShapeSpec};
use super::shape_files::{mesh_shape, polygon_from_file, Placement};
use crate::error::InputError;

/// Builds the shape `spec` found at the case key `key`; errors name the key path, e.g.
/// `domain.minus[0].radius`.
pub fn build_shape<const D: usize>(spec: &ShapeSpec, key: &str) -> Result<Shape<D>, InputError> {
    let invalid = |e: nodal_core::geometry::GeometryError| InputError::key(key, e);
    let shape: Shape<D> = match spec {
        ShapeSpec::Box { min, max } => Box::new(
            Cuboid::new(
                point(min, &format!("{key}.min"))?,
                point(max, &format!("{key}.max"))?,
            )
            .map_err(invalid)?,
        ),
        ShapeSpec::Ball { centre, radius } => {
            Box::new(Ball::new(point(centre, &format!("{key}.centre"))?, *radius).map_err(invalid)?)
        }
        ShapeSpec::HalfSpace { point: p, normal } => Box::new(
            HalfSpace::new(
                point(p, &format!("{key}.point"))?,
                point(normal, &format!("{key}.normal"))?,
            )
            .map_err(invalid)?,
        ),
        ShapeSpec::Cylinder { start, end, radius } => Box::new(
            Cylinder::new(
                point(start, &format!("{key}.start"))?,
                point(end, &format!("{key}.end"))?,
                *radius,
            )
            .map_err(invalid)?,
        ),
        ShapeSpec::Polygon { vertices, file } => match (vertices, file) {
            (Some(v), None) => Box::new(Polygon::new(v.clone()).map_err(invalid)?),
            (None, Some(f)) => Box::new(polygon_from_file(f, key)?),
            _ => {
                return Err(InputError::key(
                    key,
                    "a polygon needs exactly one of `vertices` and `file`",
                ))
            }
        },
        ShapeSpec::Mesh {
            file,
            units,
            scale,
            rotation,
            translation,
        } => {
            let placement = placement(units.metres() * scale, rotation, translation, key)?;
            mesh_shape(file, &placement, key)?
        }
        ShapeSpec::Union { parts } => {
            Box::new(Union::new(build_list(parts, &format!("{key}.parts"))?).map_err(invalid)?)
        }
        ShapeSpec::Intersection { parts } => Box::new(
            Intersection::new(build_list(parts, &format!("{key}.parts"))?).map_err(invalid)?,
        ),
        ShapeSpec::Difference { base, minus } => {
            let base = build_shape(base, &format!("{key}.base"))?;
            let minus = build_list(minus, &format!("{key}.minus"))?;
            let minus: Shape<D> = match minus.len() {
                0 => return Err(InputError::key(&format!("{key}.minus"), "lists no shape")),
                1 => minus.into_iter().next().expect("one shape"),
                _ => Box::new(Union::new(minus).map_err(invalid)?),
            };
            Box::new(Difference::new(base, minus).map_err(invalid)?)
        }
    };
    Ok(shape)
}

fn build_list<const D: usize>(specs: &[ShapeSpec], key: &str) -> Result<Vec<Shape<D>>, InputError> {
    if specs.is_empty() {
        return Err(InputError::key(key, "lists no shape"));
    }
    specs
        .iter()
        .enumerate()
        .map(|(i, s)| build_shape(s, &format!("{key}[{i}]")))
        .collect()
}

/// A point of `R^D` from a list of numbers.
pub fn point<const D: usize>(values: &[f64], key: &str) -> Result<Point<D>, InputError> {
    if values.len() != D {
        return Err(InputError::key(
            key,
            format!(
                "expected {D} numbers for dimension {D}, got {} ({values:?})",
                values.len()
            ),
        ));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(InputError::key(key, format!("{v} is not a finite number")));
    }
    Ok(Point::<D>::from_column_slice(values))
}

/// The placement `x ↦ R (s x) + t` of a surface file, from its keys: `s` (the units times
/// `scale`) positive and finite, `rotation` about a non-zero axis by a finite angle.
fn placement(
    s: f64,
    rotation: &Option<RotationSpec>,
    translation: &Option<Vec<f64>>,
    key: &str,
) -> Result<Placement, InputError> {
    if !(s > 0.0 && s.is_finite()) {
        return Err(InputError::key(
            &format!("{key}.scale"),
            format!(
                "gives the factor {s}, not a positive finite number (a mirror image would turn \
                 the surface inside out)"
            ),
        ));
    }
    let rotation = match rotation {
        None => Rotation3::identity(),
        Some(r) => {
            let axis = point::<3>(&r.axis, &format!("{key}.rotation.axis"))?;
            if axis.norm() == 0.0 || !r.degrees.is_finite() {
                return Err(InputError::key(
                    &format!("{key}.rotation"),
                    format!(
                        "needs a non-zero axis and a finite angle, got axis {:?}, degrees {}",
                        r.axis, r.degrees
                    ),
                ));
            }
            Rotation3::from_axis_angle(&Unit::new_normalize(axis), r.degrees.to_radians())
        }
    };
    let translation = match translation {
        None => Vector3::zeros(),
        Some(t) => point::<3>(t, &format!("{key}.translation"))?,
    };
    Ok(Placement {
        scale: s,
        rotation,
        translation,
    })
}
