//! Exact signed distance of a solid bounded by a closed triangulated surface (STL from CAD).

use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQueryWithLocation;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

use super::mesh_topology::{check_closed_and_oriented, enclosed_volume};
use super::{Aabb, GeometryError, Sdf};
use crate::Point;

/// The solid `Ω ⊂ R³` bounded by a closed, consistently and outward oriented triangle surface.
///
/// `φ(x) = ± |x − p(x)|` with `p(x)` the closest point of the surface (a bounding-volume
/// hierarchy query of `parry3d-f64`), negative when `(x − p(x)) · n_p ≤ 0` for the angle-weighted
/// pseudo-normal `n_p` of the feature (face, edge or vertex) that `p(x)` lies on — the sign
/// test of Bærentzen & Aanæs (2005), exact for a closed oriented surface. The distance is exact.
/// `∇φ(x) = ±(x − p(x)) / |x − p(x)|`, the normal of the nearest face on the surface itself.
#[derive(Clone)]
pub struct SurfaceMesh {
    mesh: TriMesh,
    volume: f64,
    bounds: Aabb<3>,
}

impl std::fmt::Debug for SurfaceMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SurfaceMesh")
            .field("triangles", &self.triangle_count())
            .field("volume", &self.volume)
            .field("bounds", &self.bounds)
            .finish()
    }
}

impl SurfaceMesh {
    /// The solid bounded by `triangles` (indices into `vertices`, counter-clockwise seen from
    /// outside). Refuses, naming the first bad triangle or edge:
    /// - a non-finite vertex (`NonFinitePoint`), an index out of range (`MeshIndex`), a
    ///   zero-area triangle (`DegenerateTriangle`), no triangle (`EmptyMesh`);
    /// - an edge on one triangle only (`OpenEdge`: the surface has a hole), on more than two
    ///   (`NonManifoldEdge`), or twice in the same direction (`MisorientedEdge`: neighbouring
    ///   triangles disagree on the outside);
    /// - a negative enclosed volume (`InwardMesh`: every triangle faces inward), or one that
    ///   overflows (`NonFiniteVolume`).
    ///
    /// Vertices must be shared by index (an STL reader welds equal coordinates).
    pub fn new(vertices: Vec<[f64; 3]>, triangles: Vec<[usize; 3]>) -> Result<Self, GeometryError> {
        for v in &vertices {
            super::check_finite(&Point::<3>::from(*v))?;
        }
        check_closed_and_oriented(&vertices, &triangles)?;
        let volume = enclosed_volume(&vertices, &triangles);
        if volume <= 0.0 {
            return Err(GeometryError::InwardMesh { volume });
        }
        if !volume.is_finite() {
            return Err(GeometryError::NonFiniteVolume(volume));
        }
        let too_many = || GeometryError::MeshTooLarge(triangles.len().max(vertices.len()));
        let indices = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(u32::try_from);
                Ok([
                    a.map_err(|_| too_many())?,
                    b.map_err(|_| too_many())?,
                    c.map_err(|_| too_many())?,
                ])
            })
            .collect::<Result<Vec<_>, GeometryError>>()?;
        let mut min = Point::<3>::from_element(f64::INFINITY);
        let mut max = Point::<3>::from_element(f64::NEG_INFINITY);
        for v in &vertices {
            let p = Point::<3>::from(*v);
            min = min.inf(&p);
            max = max.sup(&p);
        }
        let points = vertices
            .iter()
            .map(|v| Vector::new(v[0], v[1], v[2]))
            .collect();
        let mesh = TriMesh::with_flags(points, indices, TriMeshFlags::ORIENTED)
            .map_err(|_| GeometryError::EmptyMesh)?;
        Ok(Self {
            mesh,
            volume,
            bounds: Aabb::new(min, max),
        })
    }

    /// The enclosed volume `V = (1/6) Σ_T (a_T × b_T) · c_T`.
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.mesh.num_triangles()
    }

    /// `(φ(x), x − p(x), the unit normal of the nearest triangle)`.
    fn project(&self, x: &Point<3>) -> (f64, Vector, Vector) {
        let q = Vector::new(x[0], x[1], x[2]);
        let (projection, (triangle, _)) = self.mesh.project_local_point_and_get_location(q, false);
        let offset = q - projection.point;
        let d = offset.length();
        let face = self
            .mesh
            .triangle(triangle)
            .normal()
            .unwrap_or(Vector::ZERO);
        (if projection.is_inside { -d } else { d }, offset, face)
    }
}

impl Sdf<3> for SurfaceMesh {
    fn distance(&self, x: &Point<3>) -> f64 {
        self.project(x).0
    }

    /// `sign(φ) (x − p) / |x − p|`; on the surface (`|x − p|` below `1e-14` of the mesh size),
    /// the nearest triangle's unit normal.
    fn gradient(&self, x: &Point<3>) -> Point<3> {
        let (phi, offset, face) = self.project(x);
        let size = (self.bounds.max - self.bounds.min).amax();
        let g = if phi.abs() > 1e-14 * size {
            offset / phi
        } else {
            face
        };
        Point::<3>::new(g.x, g.y, g.z)
    }

    fn bounding_box(&self) -> Aabb<3> {
        self.bounds
    }
}
