//! A user's point cloud from a CSV or VTK file.
//!
//! - CSV (`.csv`, `.txt`): one node per row. A first row that is not all numbers is a header; its
//!   columns `x`, `y` (and `z` in 3D) are the coordinates, an optional `boundary` column (0/1)
//!   marks boundary nodes. Without a header the first `D` columns are the coordinates. Lines
//!   starting with `#` are comments.
//! - VTK (`.vtk` legacy, `.vtu`, `.vtp`): the points of the first piece; a point-data array named
//!   `boundary` marks boundary nodes. In 2D every `z` must be 0.

use std::path::Path;

use nodal_core::cloud::NodeKind;
use nodal_core::Point;
use vtkio::model::{Attribute, DataSet, IOBuffer, Piece, PieceData};

use crate::error::InputError;

/// Points read from a file, with the node kinds when the file gives them.
pub type Imported<const D: usize> = (Vec<Point<D>>, Option<Vec<NodeKind>>);

/// Reads the points of `path` (format from its extension), refusing a VTK file that declares
/// more than `max_nodes` points before its data is read.
pub fn read_points<const D: usize>(
    path: &Path,
    max_nodes: usize,
) -> Result<Imported<D>, InputError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if matches!(ext.as_str(), "vtk" | "vtu" | "vtp") {
        if let Some(n) = declared_points(path).filter(|&n| n > max_nodes as u64) {
            return Err(InputError::file(
                path,
                format!("declares {n} points, more than --max-nodes {max_nodes}"),
            ));
        }
    }
    let imported = match ext.as_str() {
        "csv" | "txt" => read_csv(path)?,
        "vtk" | "vtu" | "vtp" => read_vtk(path)?,
        _ => {
            return Err(InputError::file(
                path,
                format!(
                    "unknown point-file extension {ext:?}; expected .csv, .txt, .vtk, .vtu or .vtp"
                ),
            ))
        }
    };
    if imported.0.is_empty() {
        return Err(InputError::file(path, "holds no point"));
    }
    Ok(imported)
}

/// The node kind of a `boundary` flag: 0 interior, 1 boundary, anything else `None`.
fn kind(flag: f64) -> Option<NodeKind> {
    match flag {
        0.0 => Some(NodeKind::Interior),
        1.0 => Some(NodeKind::Boundary),
        _ => None,
    }
}

fn read_csv<const D: usize>(path: &Path) -> Result<Imported<D>, InputError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_path(path)
        .map_err(|e| InputError::file(path, format!("cannot read: {e}")))?;
    let mut columns: Vec<usize> = (0..D).collect();
    let mut boundary_column = None;
    let mut z_column = None;
    let mut points = Vec::new();
    let mut kinds = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| InputError::file(path, format!("malformed CSV: {e}")))?;
        let line = record.position().map_or(row as u64 + 1, |p| p.line());
        let is_header = row == 0 && record.iter().any(|f| f.parse::<f64>().is_err());
        if is_header {
            let find = |name: &str| record.iter().position(|f| f.eq_ignore_ascii_case(name));
            columns = ["x", "y", "z"][..D]
                .iter()
                .map(|c| {
                    find(c).ok_or_else(|| {
                        InputError::file(
                            path,
                            format!(
                                "line {line}: the header has no column {c:?} (found {:?})",
                                record.iter().collect::<Vec<_>>()
                            ),
                        )
                    })
                })
                .collect::<Result<_, _>>()?;
            boundary_column = find("boundary");
            z_column = if D == 2 { find("z") } else { None };
            continue;
        }
        let number = |c: usize, what: &str| -> Result<f64, InputError> {
            let field = record.get(c).ok_or_else(|| {
                InputError::file(
                    path,
                    format!("line {line}: missing column {} ({what})", c + 1),
                )
            })?;
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    InputError::file(
                        path,
                        format!("line {line}: {field:?} ({what}) is not a finite number"),
                    )
                })
        };
        let mut p = Point::<D>::zeros();
        for (a, &c) in columns.iter().enumerate() {
            p[a] = number(c, ["x", "y", "z"][a])?;
        }
        if let Some(c) = z_column {
            let z = number(c, "z")?;
            if z != 0.0 {
                return Err(InputError::file(
                    path,
                    format!("line {line}: z = {z} but the case is 2D"),
                ));
            }
        }
        points.push(p);
        if let Some(c) = boundary_column {
            let flag = number(c, "boundary")?;
            kinds.push(kind(flag).ok_or_else(|| {
                InputError::file(
                    path,
                    format!("line {line}: boundary flag {flag} is not 0 or 1"),
                )
            })?);
        }
    }
    Ok((points, boundary_column.map(|_| kinds)))
}

/// What a VTK reading error means to the user (vtkio's own text names parser internals).
fn vtk_error(e: &vtkio::Error) -> String {
    match e {
        vtkio::Error::Parse(_) => "is not a legacy VTK file nodal can read: it needs the header \
             `# vtk DataFile Version x.y`, a title line, ASCII or BINARY, and a POLYDATA or \
             UNSTRUCTURED_GRID data set whose POINTS list every coordinate"
            .to_string(),
        vtkio::Error::XML(e) => format!("is not a VTK XML file nodal can read ({e})"),
        vtkio::Error::IO(e) => format!("cannot be read: {e}"),
        other => format!("cannot be read as VTK: {other}"),
    }
}

/// Reads a VTK file with vtkio, whose XML reader panics on some malformed files (a data array
/// shorter than its declaration is indexed): such a panic is the file's fault, said as bad
/// input.
fn import_vtk(path: &Path) -> Result<vtkio::Vtk, InputError> {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(|| vtkio::Vtk::import(path));
    std::panic::set_hook(hook);
    match result {
        Ok(read) => read.map_err(|e| InputError::file(path, vtk_error(&e))),
        Err(_) => Err(InputError::file(
            path,
            "is not a VTK file nodal can read: its data arrays do not hold what it declares",
        )),
    }
}

/// Bytes read from the start of a VTK file to find the declared number of points.
const HEADER_BYTES: u64 = 1 << 20;

/// The number of points a VTK file declares before its data (`POINTS n` of a legacy file,
/// `NumberOfPoints="n"` of an XML one), read from its first [`HEADER_BYTES`].
fn declared_points(path: &Path) -> Option<u64> {
    use std::io::Read;
    let mut head = Vec::new();
    std::fs::File::open(path)
        .ok()?
        .take(HEADER_BYTES)
        .read_to_end(&mut head)
        .ok()?;
    let text = String::from_utf8_lossy(&head);
    let after = |marker: &str| {
        text.find(marker).and_then(|at| {
            let digits: String = text[at + marker.len()..]
                .trim_start()
                .chars()
                .take_while(char::is_ascii_digit)
                .collect();
            digits.parse().ok()
        })
    };
    after("NumberOfPoints=\"").or_else(|| after("\nPOINTS "))
}

fn read_vtk<const D: usize>(path: &Path) -> Result<Imported<D>, InputError> {
    let vtk = import_vtk(path)?;
    let (xyz, attributes) = match vtk.data {
        DataSet::PolyData { pieces, .. } => {
            let p = first_piece(pieces, path)?;
            (p.points, p.data.point)
        }
        DataSet::UnstructuredGrid { pieces, .. } => {
            let p = first_piece(pieces, path)?;
            (p.points, p.data.point)
        }
        _ => {
            return Err(InputError::file(
                path,
                "is not a point set (expected PolyData or UnstructuredGrid)",
            ))
        }
    };
    let xyz =
        to_f64(xyz).ok_or_else(|| InputError::file(path, "has non-numeric point coordinates"))?;
    let mut points = Vec::with_capacity(xyz.len() / 3);
    for (i, c) in xyz.chunks_exact(3).enumerate() {
        if D == 2 && c[2] != 0.0 {
            return Err(InputError::file(
                path,
                format!("point {i} has z = {} but the case is 2D", c[2]),
            ));
        }
        if c.iter().any(|v| !v.is_finite()) {
            return Err(InputError::file(
                path,
                format!("point {i} has a non-finite coordinate"),
            ));
        }
        points.push(Point::<D>::from_fn(|a, _| c[a]));
    }
    let kinds = attributes.into_iter().find_map(|a| match a {
        Attribute::DataArray(d) if d.name == "boundary" => to_f64(d.data),
        _ => None,
    });
    let kinds = match kinds {
        Some(flags) if flags.len() == points.len() => Some(
            flags
                .iter()
                .enumerate()
                .map(|(i, &flag)| {
                    kind(flag).ok_or_else(|| {
                        InputError::file(
                            path,
                            format!("point {i}: boundary flag {flag} is not 0 or 1"),
                        )
                    })
                })
                .collect::<Result<_, _>>()?,
        ),
        Some(flags) => {
            return Err(InputError::file(
                path,
                format!(
                    "array \"boundary\" has {} values for {} points",
                    flags.len(),
                    points.len()
                ),
            ))
        }
        None => None,
    };
    Ok((points, kinds))
}

/// The first piece of a data set, loaded (pieces may live in other files).
fn first_piece<P: PieceData>(pieces: Vec<Piece<P>>, path: &Path) -> Result<P, InputError> {
    pieces
        .into_iter()
        .next()
        .ok_or_else(|| InputError::file(path, "has no piece"))?
        .into_loaded_piece_data(Some(path))
        .map_err(|e| InputError::file(path, e))
}

fn to_f64(buffer: IOBuffer) -> Option<Vec<f64>> {
    buffer.cast_into::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::vtk::{coordinates, encode_frame, Field};

    fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn csv_with_and_without_header() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(dir.path(), "a.csv", "# comment\n0,0\n1, 0.5\n");
        let (pts, kinds) = read_points::<2>(&p, usize::MAX).unwrap();
        assert_eq!(pts.len(), 2);
        assert_eq!(pts[1], Point::<2>::new(1.0, 0.5));
        assert!(kinds.is_none());
        let p = write(dir.path(), "b.csv", "id,y,x,boundary\n0,2,1,1\n1,4,3,0\n");
        let (pts, kinds) = read_points::<2>(&p, usize::MAX).unwrap();
        assert_eq!(pts[0], Point::<2>::new(1.0, 2.0));
        assert_eq!(kinds.unwrap(), vec![NodeKind::Boundary, NodeKind::Interior]);
    }

    #[test]
    fn malformed_csv_names_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(dir.path(), "a.csv", "0,0\n1,abc\n");
        let e = read_points::<2>(&p, usize::MAX).unwrap_err().message;
        assert!(e.contains("line 2") && e.contains("abc"), "{e}");
        let p = write(dir.path(), "b.csv", "0,0,0\n1\n");
        let e = read_points::<3>(&p, usize::MAX).unwrap_err().message;
        assert!(e.contains("line 2") && e.contains("missing"), "{e}");
        let p = write(dir.path(), "c.csv", "a,b\n1,2\n");
        assert!(read_points::<2>(&p, usize::MAX)
            .unwrap_err()
            .message
            .contains("\"x\""));
        let p = write(dir.path(), "d.csv", "");
        assert!(read_points::<2>(&p, usize::MAX)
            .unwrap_err()
            .message
            .contains("no point"));
        let e = read_points::<2>(&dir.path().join("missing.csv"), usize::MAX)
            .unwrap_err()
            .message;
        assert!(e.contains("missing.csv"), "{e}");
        let p = write(dir.path(), "e.xyz", "");
        assert!(read_points::<2>(&p, usize::MAX)
            .unwrap_err()
            .message
            .contains("extension"));
    }

    #[test]
    fn vtp_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let pts = vec![
            Point::<3>::new(0.0, 1.0, 2.0),
            Point::<3>::new(3.0, 4.0, 5.0),
        ];
        let bytes = encode_frame(
            "t",
            coordinates(&pts),
            vec![Field::flag("boundary", vec![0, 1])],
        )
        .unwrap();
        let p = dir.path().join("a.vtp");
        std::fs::write(&p, bytes).unwrap();
        let (back, kinds) = read_points::<3>(&p, usize::MAX).unwrap();
        assert_eq!(back, pts);
        assert_eq!(kinds.unwrap(), vec![NodeKind::Interior, NodeKind::Boundary]);
        let e = read_points::<2>(&p, usize::MAX).unwrap_err().message;
        assert!(e.contains("z = 2"), "{e}");
        let bad = write(dir.path(), "bad.vtp", "<VTKFile>garbage");
        assert!(read_points::<3>(&bad, usize::MAX).is_err());
    }
}
