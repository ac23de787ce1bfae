//! Shapes read from files: a triangle surface (STL, OBJ) in 3D, a polygon outline (CSV) in 2D.

use std::any::Any;
use std::path::Path;

use nalgebra::{Rotation3, Vector3};
use nodal_core::geometry::{read_surface, Polygon, Shape, SurfaceMesh};

use crate::error::InputError;

/// How a surface file is placed: `x ↦ R (s x) + t`.
pub struct Placement {
    /// `s`, the units times the scale: positive and finite.
    pub scale: f64,
    /// `R`.
    pub rotation: Rotation3<f64>,
    /// `t`.
    pub translation: Vector3<f64>,
}

/// The solid bounded by the STL or OBJ surface `file`, placed by `placement`, for the case key `key`.
/// Only in 3D; a file that cannot be read or bounds no solid is refused naming the key and file.
pub fn mesh_shape<const D: usize>(
    file: &Path,
    placement: &Placement,
    key: &str,
) -> Result<Shape<D>, InputError> {
    if D != 3 {
        return Err(InputError::key(
            key,
            format!(
                "shape = \"mesh\" is a 3D solid, but the case has dimension = {D}: in 2D use \
                 shape = \"polygon\" with file = \"outline.csv\""
            ),
        ));
    }
    let file_key = format!("{key}.file");
    let bad = |e: nodal_core::geometry::GeometryError| {
        InputError::key(&file_key, format!("{}: {e}", file.display()))
    };
    let surface = read_surface(file).map_err(bad)?.mapped(|v| {
        let x = placement.rotation * (Vector3::from(v) * placement.scale) + placement.translation;
        [x[0], x[1], x[2]]
    });
    let mesh: Shape<3> =
        Box::new(SurfaceMesh::new(surface.vertices, surface.triangles).map_err(bad)?);
    // `D` is 3 here; the cast through `Any` only tells the compiler so.
    let mesh: Box<dyn Any> = Box::new(mesh);
    Ok(*mesh.downcast::<Shape<D>>().expect("D = 3"))
}

/// The polygon whose vertices the CSV file `file` lists, one `x, y` per line (commas or blanks
/// between the numbers; a first line that is not numbers is a header; `#` starts a comment).
pub fn polygon_from_file(file: &Path, key: &str) -> Result<Polygon, InputError> {
    let file_key = format!("{key}.file");
    let text = std::fs::read_to_string(file)
        .map_err(|e| InputError::key(&file_key, format!("cannot read {}: {e}", file.display())))?;
    let mut vertices = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let numbers: Result<Vec<f64>, _> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|w| !w.is_empty())
            .map(str::parse::<f64>)
            .collect();
        match numbers {
            Ok(v) if v.len() == 2 => vertices.push([v[0], v[1]]),
            Err(_) if vertices.is_empty() && n == 0 => {}
            _ => {
                return Err(InputError::key(
                    &file_key,
                    format!(
                        "{} line {}: expected two numbers `x, y`, got {line:?}",
                        file.display(),
                        n + 1
                    ),
                ))
            }
        }
    }
    Polygon::new(vertices)
        .map_err(|e| InputError::key(&file_key, format!("{}: {e}", file.display())))
}
