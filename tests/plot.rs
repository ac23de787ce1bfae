//! `nodal plot` end to end: a frame and the energies of a short dynamics run as a PNG, the colour
//! bar over the field's range, and exit status 2 naming an unknown field, frame or directory.

mod common;

use std::path::{Path, PathBuf};

use common::{nodal, stderr};

/// A short run of the oscillating plate (two frames and energy.csv), shared by the `plot`
/// tests; the temporary folder lives as long as the test process.
fn plate_run() -> &'static Path {
    static RUN: std::sync::OnceLock<(tempfile::TempDir, PathBuf)> = std::sync::OnceLock::new();
    let (_, dir) = RUN.get_or_init(|| {
        let out = tempfile::tempdir().unwrap();
        let dir = out.path().join("plate");
        let o = nodal(&[
            "run",
            "cases/oscillating_plate.toml",
            "--set",
            "dynamics.end_time=0.01",
            "--set",
            "dynamics.frames=2",
            "--out",
            dir.to_str().unwrap(),
            "-q",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        (out, dir)
    });
    dir
}

/// Width and height from the IHDR chunk of a PNG file, after checking its signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 24, "{} bytes", bytes.len());
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn plot_draws_a_frame_and_the_energies_of_a_dynamics_run() {
    let dir = plate_run();
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("pictures/plate.png");
    let o = nodal(&[
        "plot",
        dir.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bytes = std::fs::read(&png).unwrap();
    let (w, h) = png_size(&bytes);
    // The frame panel and the energy panel below it.
    assert_eq!(w, 1000);
    assert!(h > 500, "{w}×{h}");
    // A blank picture of this size compresses to a few kB; dots, labels and curves do not.
    assert!(bytes.len() > 20_000, "{} bytes", bytes.len());
    let said = stderr(&o);
    assert!(
        said.contains("oscillating_plate_0002.vtp") && said.contains("von_mises"),
        "{said}"
    );
    assert!(said.contains("energy.csv"), "{said}");

    // The default file, another frame, a component and no energy panel.
    let o = nodal(&[
        "plot",
        dir.to_str().unwrap(),
        "--frame",
        "0",
        "--field",
        "velocity.y",
        "--no-energy",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    let bytes = std::fs::read(dir.join("oscillating_plate.png")).unwrap();
    let (w, h) = png_size(&bytes);
    assert!(w == 1000 && h < 500, "{w}×{h}");
}

#[test]
fn plot_colour_bar_spans_the_field_range() {
    use nodal_cli::io::plot::{plot, read::read_frame, FrameChoice, PlotOptions};
    let dir = plate_run();
    let out = tempfile::tempdir().unwrap();
    let report = plot(&PlotOptions {
        directory: dir.to_path_buf(),
        out: Some(out.path().join("peak.png")),
        field: Some("von_mises".into()),
        frame: FrameChoice::Peak,
        energy: true,
    })
    .unwrap();
    let frame = read_frame(&report.frame_file).unwrap();
    let values = &frame.field("von_mises").unwrap().values;
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(hi > lo && lo >= 0.0);
    assert_eq!(report.range, (lo, hi));
    // The plate is released with its bending-mode velocity: the peak is not the first frame.
    assert!(report.frame.0 > 0, "{report}");
}

#[test]
fn plot_names_an_unknown_field_or_frame_and_exits_2() {
    let dir = plate_run();
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("x.png");
    for (option, value, named) in [
        ("--field", "no_such_field", "no_such_field"),
        ("--field", "von_mises.x", "von_mises.x"),
        ("--frame", "99", "99"),
        ("--frame", "first", "first"),
    ] {
        let o = nodal(&[
            "plot",
            dir.to_str().unwrap(),
            option,
            value,
            "--out",
            png.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{option} {value}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(option) && err.contains(named), "{err}");
        assert!(!png.exists());
    }
}

#[test]
fn plot_without_a_series_exits_2_naming_the_directory() {
    let out = tempfile::tempdir().unwrap();
    std::fs::write(out.path().join("summary.json"), "{}").unwrap();
    let missing = out.path().join("missing");
    for dir in [out.path(), missing.as_path()] {
        let o = nodal(&["plot", dir.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(dir.to_str().unwrap()), "{err}");
    }
    assert!(stderr(&nodal(&["plot", out.path().to_str().unwrap()])).contains(".pvd"));
}

/// RGB pixels of a PNG file: (width, height, pixels).
fn decode(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb, "{path:?}");
    buf.truncate(info.buffer_size());
    let pixels = buf.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    (info.width, info.height, pixels)
}

/// A dynamics run leaves `energy.png` (one panel) and `probes.png` (a displacement, a
/// velocity, a stress and a Jacobian panel): the size of their panels, and drawn, not blank — the curves' colours are
/// there (kinetic energy blue, the total black, the first probe column blue).
#[test]
fn a_dynamics_run_leaves_pictures_of_its_energies_and_probes() {
    let dir = plate_run();
    let blue = [0, 114, 178];
    for (file, panels) in [("energy.png", 1), ("probes.png", 4)] {
        let (w, h, pixels) = decode(&dir.join(file));
        assert_eq!((w, h), (1000, 44 + 300 * panels), "{file}");
        let drawn = pixels.iter().filter(|p| **p != [255, 255, 255]).count();
        assert!(
            drawn > pixels.len() / 50,
            "{file}: {drawn} of {} pixels drawn",
            pixels.len()
        );
        let curve = pixels.iter().filter(|p| **p == blue).count();
        assert!(curve > 500, "{file}: {curve} blue pixels");
    }
    let (_, _, energy) = decode(&dir.join("energy.png"));
    assert!(energy.iter().filter(|p| **p == [0, 0, 0]).count() > 500);
    let manifest = std::fs::read_to_string(dir.join(".nodal.manifest")).unwrap();
    assert!(
        manifest.contains("energy.png") && manifest.contains("probes.png"),
        "{manifest}"
    );
}
