//! Cases too big for the machine are refused before anything is allocated (issue 15): the
//! memory of the neighbour pairs against `--max-memory`, the node count of a study's clouds
//! together, the points a VTK file declares; and a malformed VTK file is bad input, not a
//! crash of the reader.

mod common;

use common::{nodal, stderr};

fn refused(args: &[&str], expected: &str) {
    let o = nodal(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    assert!(stderr(&o).contains(expected), "{args:?}: {}", stderr(&o));
}

#[test]
fn a_case_too_big_is_refused_before_it_allocates() {
    refused(
        &[
            "check",
            "cases/oscillating_plate.toml",
            "-q",
            "--max-memory",
            "1M",
        ],
        "cloud.spacing: the run needs at least 1.8 MiB (its neighbour pairs alone), more than \
         --max-memory (1.0 MiB)",
    );
    refused(
        &[
            "check",
            "cases/oscillating_plate.toml",
            "-q",
            "--max-memory",
            "8X",
        ],
        "unknown unit 'X'",
    );
    refused(
        &[
            "check",
            "cases/poisson_square.toml",
            "-q",
            "--set",
            "study.spacings=[0.0003, 0.0003]",
        ],
        "study.spacings: the runs give about 2.225e7 nodes together",
    );
    let o = nodal(&[
        "check",
        "cases/oscillating_plate.toml",
        "-q",
        "--max-memory",
        "1G",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_direct_factor_too_big_is_refused_before_it_is_allocated() {
    // 3D cube at h = 0.05 (9261 nodes): the pairs need 47 MB, the exact correction's factor of
    // S 197 MB (its symbolic analysis says so before the numeric factorisation).
    refused(
        &[
            "check",
            "cases/operators_box_3d.toml",
            "-q",
            "--set",
            "cloud.spacing=0.05",
            "--max-memory",
            "100M",
        ],
        "operators.correction: the exact correction's Cholesky factor needs 187.9 MiB, more \
         than the 100.0 MiB allowed (--max-memory, or the memory available when the run \
         started): use correction = \"approximate\"",
    );
    // 3D patch at h = 0.1 (1331 nodes): the correction's factor takes 9 MB, the Cholesky factor
    // of K 144 MB; the conjugate gradient needs no factor and runs within the same limit.
    let out = tempfile::tempdir().unwrap();
    let at = |method: &str| {
        nodal(&[
            "run",
            "cases/patch_elasticity_3d.toml",
            "-q",
            "--set",
            "cloud.spacing=0.1",
            "--set",
            &format!("solver.method=\"{method}\""),
            "--max-memory",
            "64M",
            "--out",
            out.path().to_str().unwrap(),
        ])
    };
    for (method, expected) in [
        ("auto", "Cholesky factor of K needs 137.1 MiB"),
        ("cholesky", "Cholesky factor of K needs 137.1 MiB"),
        ("lu", "LU factor of K needs 274.1 MiB"),
    ] {
        let o = at(method);
        assert_eq!(o.status.code(), Some(2), "{method}: {}", stderr(&o));
        let message = format!("solver.method: the sparse {expected}, more than the 64.0 MiB");
        assert!(stderr(&o).contains(&message), "{method}: {}", stderr(&o));
    }
    assert!(!out.path().join("summary.json").exists());
    let o = at("cg");
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn vtk_files_that_declare_too_much_or_hold_too_little_are_refused() {
    let out = tempfile::tempdir().unwrap();
    let big = out.path().join("big.vtk");
    let mut bytes =
        b"# vtk DataFile Version 2.0\nbig\nBINARY\nDATASET POLYDATA\nPOINTS 1000000000 float\n"
            .to_vec();
    bytes.extend([0u8; 36]);
    std::fs::write(&big, bytes).unwrap();
    let short = out.path().join("short.vtu");
    std::fs::write(
        &short,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" \
         byte_order=\"LittleEndian\"><UnstructuredGrid><Piece NumberOfPoints=\"3\" \
         NumberOfCells=\"0\"><Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" \
         format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points><Cells><DataArray type=\"Int32\" \
         Name=\"connectivity\" format=\"ascii\"></DataArray><DataArray type=\"Int32\" \
         Name=\"offsets\" format=\"ascii\"></DataArray><DataArray type=\"UInt8\" Name=\"types\" \
         format=\"ascii\"></DataArray></Cells></Piece></UnstructuredGrid></VTKFile>\n",
    )
    .unwrap();
    for (file, expected) in [
        (&big, "declares 1000000000 points, more than --max-nodes"),
        (&short, "its data arrays do not hold what it declares"),
    ] {
        let o = common::check_point_file("cases/patch_diffusion_2d.toml", file);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{}", stderr(&o));
    }
}
