//! Errors of geometry construction and queries.

/// What can go wrong when building a shape or querying one. Every variant carries the offending
/// value so that a message can say what was wrong.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GeometryError {
    /// A box whose corners are not finite or not ordered (`min < max` in every component).
    #[error(
        "invalid box: need finite min < max in every component, got min = {min:?}, max = {max:?}"
    )]
    InvalidBox {
        /// The lower corner given.
        min: Vec<f64>,
        /// The upper corner given.
        max: Vec<f64>,
    },
    /// A radius that is not a positive finite number.
    #[error("radius must be positive and finite, got {0}")]
    NonPositiveRadius(f64),
    /// A point (centre, axis end, half-space anchor) with a non-finite coordinate.
    #[error("point has a non-finite coordinate: {0:?}")]
    NonFinitePoint(Vec<f64>),
    /// A normal vector of zero or non-finite length.
    #[error("normal vector {0:?} has zero or non-finite length")]
    ZeroNormal(Vec<f64>),
    /// A cylinder axis `[a, b]` of zero length.
    #[error("cylinder axis has zero length: a = b = {0:?}")]
    ZeroAxis(Vec<f64>),
    /// A polygon with fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
    /// A polygon vertex with a non-finite coordinate.
    #[error("polygon vertex {index} is not finite: {vertex:?}")]
    NonFiniteVertex {
        /// Index of the vertex in the list given.
        index: usize,
        /// Its coordinates.
        vertex: [f64; 2],
    },
    /// The same vertex given twice.
    #[error("polygon vertices {first} and {second} coincide at {vertex:?}")]
    RepeatedVertex {
        /// Index of the first occurrence.
        first: usize,
        /// Index of the repetition.
        second: usize,
        /// The repeated coordinates.
        vertex: [f64; 2],
    },
    /// A polygon whose enclosed area is (numerically) zero.
    #[error("polygon is degenerate: signed area {area} is zero relative to its size")]
    DegeneratePolygon {
        /// The signed area computed by the shoelace formula.
        area: f64,
    },
    /// Two edges of a polygon that cross or overlap.
    #[error("polygon is not simple: edges {edge_a} and {edge_b} intersect")]
    SelfIntersectingPolygon {
        /// Index of the first edge (edge `k` joins vertices `k` and `k + 1`).
        edge_a: usize,
        /// Index of the second edge.
        edge_b: usize,
    },
    /// A union, intersection or difference built from no parts.
    #[error("a CSG combination needs at least one part")]
    EmptyCsg,
    /// A query that needs a bounded shape got one with an infinite bounding box.
    #[error("shape is unbounded: bounding box min = {min:?}, max = {max:?}")]
    Unbounded {
        /// Lower corner of the bounding box.
        min: Vec<f64>,
        /// Upper corner of the bounding box.
        max: Vec<f64>,
    },
    /// A sampling grid with an unusable number of cells per axis (zero, or too many in total).
    #[error("invalid number of cells per axis: {0} (must be ≥ 1, and the total must fit in memory indices)")]
    InvalidCellCount(usize),
    /// The segment endpoints given to [`crossing`](super::crossing) do not bracket the boundary.
    #[error("segment does not cross the boundary from inside to outside: φ(a) = {phi_a}, φ(b) = {phi_b} (need φ(a) < 0 ≤ φ(b))")]
    NoCrossing {
        /// `φ` at the start point (should be `< 0`).
        phi_a: f64,
        /// `φ` at the end point (should be `≥ 0`).
        phi_b: f64,
    },
    /// A surface mesh with no triangle.
    #[error("the surface mesh has no triangle")]
    EmptyMesh,
    /// A triangle naming a vertex that does not exist.
    #[error("triangle {triangle} names vertex {index}, which does not exist")]
    MeshIndex {
        /// Index of the triangle.
        triangle: usize,
        /// The vertex index out of range.
        index: usize,
    },
    /// A triangle of zero area (two vertices equal, or all three on a line).
    #[error("triangle {triangle} has zero area")]
    DegenerateTriangle {
        /// Index of the triangle.
        triangle: usize,
    },
    /// An edge on one triangle only: the surface has a hole, so it bounds no solid.
    #[error("the surface is not closed: edge ({}, {}) of triangle {triangle}, from the vertex at {point:?}, borders no other triangle", edge[0], edge[1])]
    OpenEdge {
        /// The vertex indices of the edge, in the triangle's order.
        edge: [usize; 2],
        /// The coordinates of the edge's first vertex.
        point: [f64; 3],
        /// Index of the triangle.
        triangle: usize,
    },
    /// An edge shared by more than two triangles.
    #[error("the surface is not manifold: edge ({}, {}) of triangle {triangle}, from the vertex at {point:?}, borders more than two triangles", edge[0], edge[1])]
    NonManifoldEdge {
        /// The vertex indices of the edge.
        edge: [usize; 2],
        /// The coordinates of the edge's first vertex.
        point: [f64; 3],
        /// Index of the first triangle holding it.
        triangle: usize,
    },
    /// Two triangles that run along their shared edge in the same direction: they disagree on
    /// which side is outside.
    #[error("the surface is not consistently oriented: triangles {} and {} both run along edge ({}, {}) from the vertex at {point:?} in the same direction", triangles[0], triangles[1], edge[0], edge[1])]
    MisorientedEdge {
        /// The vertex indices of the edge.
        edge: [usize; 2],
        /// The coordinates of the edge's first vertex.
        point: [f64; 3],
        /// The two triangles.
        triangles: [usize; 2],
    },
    /// A closed surface whose triangles all face inward.
    #[error("the surface faces inward: its enclosed volume is {volume} (the triangles must turn counter-clockwise seen from outside)")]
    InwardMesh {
        /// The signed enclosed volume.
        volume: f64,
    },
    /// A surface whose enclosed volume overflows.
    #[error("the surface's enclosed volume {0} is not finite (coordinates too large)")]
    NonFiniteVolume(f64),
    /// More vertices or triangles than 32-bit indices hold.
    #[error("the surface mesh is too large: {0} vertices or triangles (at most 2^32)")]
    MeshTooLarge(usize),
    /// A surface file that cannot be read.
    #[error("cannot read the surface mesh: {0}")]
    UnreadableMesh(String),
}
