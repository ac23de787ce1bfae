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
