use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{read_stl, Cuboid, GeometryError, Sdf, SurfaceMesh, TriangleSurface};
use crate::Point;

/// The unit cube `[0, 1]³`: vertex `x + 2y + 4z`, two outward triangles per face.
fn cube() -> TriangleSurface {
    TriangleSurface {
        vertices: (0..8)
            .map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64])
            .collect(),
        triangles: vec![
            [0, 2, 1],
            [1, 2, 3], // z = 0
            [4, 5, 6],
            [5, 7, 6], // z = 1
            [0, 1, 4],
            [1, 5, 4], // y = 0
            [2, 6, 3],
            [3, 6, 7], // y = 1
            [0, 4, 2],
            [2, 4, 6], // x = 0
            [1, 3, 5],
            [3, 7, 5], // x = 1
        ],
    }
}

fn solid(s: TriangleSurface) -> Result<SurfaceMesh, GeometryError> {
    SurfaceMesh::new(s.vertices, s.triangles)
}

#[test]
fn the_cube_mesh_has_the_signed_distance_of_the_cube() {
    let mesh = solid(cube()).unwrap();
    let exact = Cuboid::new(Point::<3>::zeros(), Point::<3>::from_element(1.0)).unwrap();
    assert_eq!(mesh.triangle_count(), 12);
    assert!((mesh.volume() - 1.0).abs() < 1e-15);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut inside = 0;
    for _ in 0..4000 {
        let x = Point::<3>::from_fn(|_, _| rng.random_range(-1.0..2.0));
        let (phi, want) = (mesh.distance(&x), exact.distance(&x));
        assert!(
            (phi - want).abs() < 1e-12,
            "x = {x:?}: mesh {phi}, cube {want}"
        );
        inside += usize::from(phi < 0.0);
        // Where the nearest face is unique the gradients agree (ties are the medial axis).
        let q: Vec<f64> = (0..3).map(|k| (x[k] - 0.5).abs()).collect();
        let unambiguous = phi > 0.0 || {
            let mut s = q.clone();
            s.sort_by(f64::total_cmp);
            s[2] - s[1] > 1e-6
        };
        if unambiguous {
            let (g, w) = (mesh.gradient(&x), exact.gradient(&x));
            assert!((g - w).norm() < 1e-9, "x = {x:?}: mesh {g:?}, cube {w:?}");
        }
    }
    // About (1/27) of the samples fall in the cube.
    assert!((100..200).contains(&inside), "{inside} samples inside");
    // On a face the gradient is the face normal.
    let on_face = Point::<3>::new(0.3, 0.6, 1.0);
    assert!(mesh.distance(&on_face).abs() < 1e-15);
    assert!((mesh.gradient(&on_face) - Point::<3>::z()).norm() < 1e-12);
    let b = mesh.bounding_box();
    assert_eq!((b.min, b.max), (Point::zeros(), Point::from_element(1.0)));
}

#[test]
fn a_surface_that_bounds_no_solid_is_refused_with_its_first_bad_edge() {
    let mut open = cube();
    open.triangles.remove(3); // [5, 7, 6]: its neighbour [4, 5, 6] loses edge (6, 5)
    assert_eq!(
        solid(open).unwrap_err(),
        GeometryError::OpenEdge {
            edge: [5, 6],
            point: [1.0, 0.0, 1.0],
            triangle: 2
        }
    );
    let mut flipped = cube();
    flipped.triangles[1] = [1, 3, 2];
    assert!(matches!(
        solid(flipped).unwrap_err(),
        GeometryError::MisorientedEdge {
            triangles: [0, 1],
            ..
        }
    ));
    let mut fin = cube();
    fin.vertices.push([2.0, 0.0, 0.0]);
    fin.triangles.extend([[1, 8, 5], [5, 8, 1]]);
    assert!(matches!(
        solid(fin).unwrap_err(),
        GeometryError::NonManifoldEdge { .. } | GeometryError::MisorientedEdge { .. }
    ));
    let mut inward = cube();
    inward.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    assert_eq!(
        solid(inward).unwrap_err(),
        GeometryError::InwardMesh { volume: -1.0 }
    );
    let mut flat = cube();
    flat.vertices[3] = [0.5, 0.5, 0.0];
    flat.triangles[1] = [0, 3, 3];
    assert!(matches!(
        solid(flat).unwrap_err(),
        GeometryError::DegenerateTriangle { triangle: 1 }
    ));
    let mut missing = cube();
    missing.triangles[4] = [0, 1, 9];
    assert_eq!(
        solid(missing).unwrap_err(),
        GeometryError::MeshIndex {
            triangle: 4,
            index: 9
        }
    );
    assert_eq!(
        SurfaceMesh::new(vec![], vec![]).unwrap_err(),
        GeometryError::EmptyMesh
    );
    let mut nan = cube();
    nan.vertices[0][2] = f64::NAN;
    assert!(matches!(
        solid(nan).unwrap_err(),
        GeometryError::NonFinitePoint(_)
    ));
}

#[test]
fn stl_files_binary_and_ascii_read_into_the_same_solid() {
    let dir = tempfile::tempdir().unwrap();
    let c = cube().mapped(|[x, y, z]| [2.0 * x - 1.0, 3.0 * y, z + 0.5]);
    let facets: Vec<stl_io::Triangle> = c
        .triangles
        .iter()
        .map(|t| stl_io::Triangle {
            normal: stl_io::Normal::new([0.0; 3]),
            vertices: t.map(|i| stl_io::Vertex::new(c.vertices[i].map(|v| v as f32))),
        })
        .collect();
    let binary = dir.path().join("cube.stl");
    stl_io::write_stl(&mut std::fs::File::create(&binary).unwrap(), facets.iter()).unwrap();
    let mut ascii = String::from("solid cube\n");
    for f in &facets {
        ascii += "facet normal 0 0 0\n outer loop\n";
        for v in &f.vertices {
            ascii += &format!("  vertex {} {} {}\n", v.0[0], v.0[1], v.0[2]);
        }
        ascii += " endloop\nendfacet\n";
    }
    ascii += "endsolid cube\n";
    let text = dir.path().join("cube_ascii.stl");
    std::fs::write(&text, ascii).unwrap();
    for path in [&binary, &text] {
        let surface = read_stl(path).unwrap();
        assert_eq!(surface.vertices.len(), 8, "{path:?}: vertices welded");
        let mesh = solid(surface).unwrap();
        assert!(
            (mesh.volume() - 6.0).abs() < 1e-12,
            "{path:?}: {}",
            mesh.volume()
        );
        assert!((mesh.distance(&Point::<3>::new(0.0, 1.5, 1.0)) + 0.5).abs() < 1e-12);
    }
    let missing = read_stl(&dir.path().join("none.stl")).unwrap_err();
    assert!(matches!(missing, GeometryError::UnreadableMesh(_)));
}

#[test]
fn an_obj_file_of_quads_reads_into_the_same_solid() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cube.OBJ");
    let mut text = String::from("# the unit cube, quads counter-clockwise seen from outside\n");
    for v in cube().vertices {
        text += &format!("v {} {} {}\n", v[0], v[1], v[2]);
    }
    for q in [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ] {
        text += &format!("f {} {} {} {}\n", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
    }
    std::fs::write(&path, text).unwrap();
    let surface = super::read_surface(&path).unwrap();
    assert_eq!((surface.vertices.len(), surface.triangles.len()), (8, 12));
    let mesh = solid(surface).unwrap();
    assert!((mesh.volume() - 1.0).abs() < 1e-15);
    let exact = Cuboid::new(Point::<3>::zeros(), Point::<3>::from_element(1.0)).unwrap();
    for x in [
        Point::<3>::new(0.2, 0.5, 0.7),
        Point::<3>::new(1.5, -0.3, 0.4),
    ] {
        assert!((mesh.distance(&x) - exact.distance(&x)).abs() < 1e-12);
    }
    let other = dir.path().join("cube.ply");
    std::fs::write(&other, "ply").unwrap();
    assert!(matches!(
        super::read_surface(&other).unwrap_err(),
        GeometryError::UnreadableMesh(m) if m.contains("neither .stl nor .obj")
    ));
}
