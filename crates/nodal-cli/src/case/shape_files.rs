//! Shapes read from files: a triangle surface (STL, OBJ) in 3D, a polygon outline (CSV) in 2D.

use std::any::Any;
use std::path::Path;

use nalgebra::{Rotation3, Vector3};
use nodal_core::geometry::{read_surface, Polygon, Shape, SurfaceMesh};

use crate::error::InputError;
use crate::io::import::read_points;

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

/// The polygon whose vertices the CSV file `file` lists, read as a 2D point file of
/// `cloud.file` is ([`read_points`]: `x, y` per line, an optional header naming `x` and `y`,
/// `#` comments), its errors named under `key.file`.
pub fn polygon_from_file(file: &Path, key: &str) -> Result<Polygon, InputError> {
    let file_key = format!("{key}.file");
    let (points, _) =
        read_points::<2>(file, usize::MAX).map_err(|e| InputError::key(&file_key, e.message))?;
    let vertices = points.iter().map(|p| [p[0], p[1]]).collect();
    Polygon::new(vertices)
        .map_err(|e| InputError::key(&file_key, format!("{}: {e}", file.display())))
}
