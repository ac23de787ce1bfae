//! Closed triangle surfaces of known solids, written as ASCII STL for the geometry tests.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::Path;

/// Vertices and outward triangles (counter-clockwise seen from outside).
pub struct Surface {
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[usize; 3]>,
}

impl Surface {
    /// The enclosed volume `(1/6) Σ (a × b) · c`, computed here independently of nodal.
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i]);
                let n = [
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ];
                n[0] * c[0] + n[1] * c[1] + n[2] * c[2]
            })
            .sum::<f64>()
            / 6.0
    }

    /// The surface scaled by `factor`.
    pub fn mapped(mut self, factor: f64) -> Self {
        self.vertices
            .iter_mut()
            .for_each(|v| *v = v.map(|x| x * factor));
        self
    }

    /// Writes the surface as an ASCII STL file.
    pub fn write_stl(&self, path: &Path) {
        let mut text = String::from("solid test\n");
        for t in &self.triangles {
            text += "facet normal 0 0 0\nouter loop\n";
            for &i in t {
                let [x, y, z] = self.vertices[i];
                text += &format!("vertex {x:e} {y:e} {z:e}\n");
            }
            text += "endloop\nendfacet\n";
        }
        text += "endsolid test\n";
        std::fs::write(path, text).unwrap();
    }
}

/// The sphere of radius `radius` about `centre`: the octahedron with each face split into 4
/// `levels` times, every new vertex pushed out to the sphere (8·4^levels triangles).
pub fn sphere(centre: [f64; 3], radius: f64, levels: usize) -> Surface {
    let mut unit: Vec<[f64; 3]> = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let mut triangles = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    for _ in 0..levels {
        let mut middle: HashMap<(usize, usize), usize> = HashMap::new();
        let mut split = |a: usize, b: usize, unit: &mut Vec<[f64; 3]>| {
            *middle.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m: Vec<f64> = (0..3).map(|k| unit[a][k] + unit[b][k]).collect();
                let n = m.iter().map(|v| v * v).sum::<f64>().sqrt();
                unit.push([m[0] / n, m[1] / n, m[2] / n]);
                unit.len() - 1
            })
        };
        triangles = triangles
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (
                    split(a, b, &mut unit),
                    split(b, c, &mut unit),
                    split(c, a, &mut unit),
                );
                [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
            })
            .collect();
    }
    Surface {
        vertices: unit
            .iter()
            .map(|u| [0, 1, 2].map(|k| centre[k] + radius * u[k]))
            .collect(),
        triangles,
    }
}

/// The torus about the z axis through `centre`, tube radius `minor` at distance `major`:
/// a `(n_major × n_minor)` grid of quads, two triangles each.
pub fn torus(centre: [f64; 3], major: f64, minor: f64, n_major: usize, n_minor: usize) -> Surface {
    let index = |i: usize, j: usize| (i % n_major) * n_minor + j % n_minor;
    let mut vertices = Vec::with_capacity(n_major * n_minor);
    for i in 0..n_major {
        let u = 2.0 * PI * i as f64 / n_major as f64;
        for j in 0..n_minor {
            let v = 2.0 * PI * j as f64 / n_minor as f64;
            let r = major + minor * v.cos();
            vertices.push([
                centre[0] + r * u.cos(),
                centre[1] + r * u.sin(),
                centre[2] + minor * v.sin(),
            ]);
        }
    }
    let mut triangles = Vec::with_capacity(2 * n_major * n_minor);
    for i in 0..n_major {
        for j in 0..n_minor {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    Surface {
        vertices,
        triangles,
    }
}
