//! Is a triangle list the boundary of a solid? Closed, consistently oriented, outward.

use std::collections::HashMap;

use super::GeometryError;

/// Checks that `triangles` (vertex indices into `vertices`) bound a solid: every index is in
/// range, no triangle has zero area, and every directed edge `(a, b)` of a triangle is met by
/// exactly one other triangle holding `(b, a)` — so the surface is closed (no edge on one
/// triangle), manifold (no edge on three) and consistently oriented (no edge twice in the same
/// direction). Errors name the first bad triangle and edge in the list's order.
pub(super) fn check_closed_and_oriented(
    vertices: &[[f64; 3]],
    triangles: &[[usize; 3]],
) -> Result<(), GeometryError> {
    if triangles.is_empty() {
        return Err(GeometryError::EmptyMesh);
    }
    for (t, tri) in triangles.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| i >= vertices.len()) {
            return Err(GeometryError::MeshIndex { triangle: t, index });
        }
        let [a, b, c] = tri.map(|i| vertices[i]);
        let scale = (0..3)
            .map(|k| (b[k] - a[k]).abs() + (c[k] - a[k]).abs())
            .sum::<f64>();
        if twice_area(a, b, c) <= 1e-14 * scale * scale {
            return Err(GeometryError::DegenerateTriangle { triangle: t });
        }
    }
    // Directed edge → the triangles holding it, in list order.
    let mut holders: HashMap<(usize, usize), Vec<usize>> =
        HashMap::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for (a, b) in edges(tri) {
            holders.entry((a, b)).or_default().push(t);
        }
    }
    for (t, tri) in triangles.iter().enumerate() {
        for (a, b) in edges(tri) {
            let same = &holders[&(a, b)];
            if same.len() > 1 {
                return Err(GeometryError::MisorientedEdge {
                    edge: [a, b],
                    point: vertices[a],
                    triangles: [same[0], same[1]],
                });
            }
            match holders.get(&(b, a)).map_or(0, Vec::len) {
                0 => {
                    return Err(GeometryError::OpenEdge {
                        edge: [a, b],
                        point: vertices[a],
                        triangle: t,
                    })
                }
                1 => {}
                _ => {
                    return Err(GeometryError::NonManifoldEdge {
                        edge: [a, b],
                        point: vertices[a],
                        triangle: t,
                    })
                }
            }
        }
    }
    Ok(())
}

/// The three directed edges `(v0, v1), (v1, v2), (v2, v0)`.
fn edges(tri: &[usize; 3]) -> [(usize, usize); 3] {
    [(tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])]
}

/// `|(b − a) × (c − a)|`.
fn twice_area(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let n = cross(sub(b, a), sub(c, a));
    (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
}

pub(super) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The volume enclosed by a closed oriented surface, by the divergence theorem:
/// `V = (1/6) Σ_T (a_T × b_T) · c_T` (positive when the triangles turn counter-clockwise seen
/// from outside).
pub(super) fn enclosed_volume(vertices: &[[f64; 3]], triangles: &[[usize; 3]]) -> f64 {
    let origin = vertices[triangles[0][0]];
    triangles
        .iter()
        .map(|tri| {
            let [a, b, c] = tri.map(|i| sub(vertices[i], origin));
            let n = cross(a, b);
            n[0] * c[0] + n[1] * c[1] + n[2] * c[2]
        })
        .sum::<f64>()
        / 6.0
}
