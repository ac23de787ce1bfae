//! Triangle surfaces read from STL files (binary or ASCII).

use std::path::Path;

use super::GeometryError;

/// A triangle surface with shared vertices: what a surface file holds, before it is checked to
/// bound a solid ([`SurfaceMesh::new`](super::SurfaceMesh::new)).
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleSurface {
    /// Vertex coordinates.
    pub vertices: Vec<[f64; 3]>,
    /// Vertex indices of each triangle, counter-clockwise seen from outside.
    pub triangles: Vec<[usize; 3]>,
}

impl TriangleSurface {
    /// The surface with every vertex mapped by `f` (a change of units, a rigid placement).
    pub fn mapped(mut self, f: impl Fn([f64; 3]) -> [f64; 3]) -> Self {
        for v in &mut self.vertices {
            *v = f(*v);
        }
        self
    }
}

/// Reads a binary or ASCII STL file. Vertices with equal (single-precision) coordinates are
/// welded into one, so neighbouring triangles share their edges; the facet normals of the file
/// are ignored (the vertex order gives the orientation).
pub fn read_stl(path: &Path) -> Result<TriangleSurface, GeometryError> {
    let unreadable = |e: std::io::Error| GeometryError::UnreadableMesh(e.to_string());
    let mut file = std::io::BufReader::new(std::fs::File::open(path).map_err(unreadable)?);
    let mesh = stl_io::read_stl(&mut file).map_err(unreadable)?;
    Ok(TriangleSurface {
        vertices: mesh.vertices.iter().map(|v| v.0.map(f64::from)).collect(),
        triangles: mesh.faces.iter().map(|f| f.vertices).collect(),
    })
}
