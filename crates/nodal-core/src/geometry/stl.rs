//! Triangle surfaces read from files: STL (binary or ASCII) and Wavefront OBJ.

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

/// Reads a Wavefront OBJ file: its vertices (`v`) and faces (`f`, polygons split into
/// triangles by fans), every object of the file in one surface; the vertices of a face are in
/// its order, so the orientation is the file's.
pub fn read_obj(path: &Path) -> Result<TriangleSurface, GeometryError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        ..tobj::LoadOptions::default()
    };
    let (models, _) =
        tobj::load_obj(path, &options).map_err(|e| GeometryError::UnreadableMesh(e.to_string()))?;
    let mut surface = TriangleSurface {
        vertices: Vec::new(),
        triangles: Vec::new(),
    };
    for model in &models {
        let offset = surface.vertices.len();
        let mesh = &model.mesh;
        surface
            .vertices
            .extend(mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        surface.triangles.extend(
            mesh.indices
                .chunks_exact(3)
                .map(|t| [0, 1, 2].map(|k| offset + t[k] as usize)),
        );
    }
    Ok(surface)
}

/// Reads a surface file by its extension: `.stl` ([`read_stl`]) or `.obj` ([`read_obj`]),
/// in any case of letters.
pub fn read_surface(path: &Path) -> Result<TriangleSurface, GeometryError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("stl") => read_stl(path),
        Some("obj") => read_obj(path),
        _ => Err(GeometryError::UnreadableMesh(format!(
            "{} is neither .stl nor .obj",
            path.display()
        ))),
    }
}
