//! Reading an output directory back for `nodal plot`: the `.pvd` series, one `.vtp` frame
//! (through vtkio's reader), `energy.csv` and what `summary.json` says about the case.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use vtkio::model::{Attribute, DataSet, Piece};
use vtkio::Vtk;

use crate::error::InputError;

/// The frames listed by a `.pvd` file.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesFile {
    /// Path of the `.pvd` file.
    pub path: PathBuf,
    /// Name of the series (the file stem; `case.name` for files of `nodal run`).
    pub name: String,
    /// `(timestep, frame path)` in the order of the file.
    pub frames: Vec<(f64, PathBuf)>,
}

/// What `summary.json` (if present) says about the run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunInfo {
    /// `case`.
    pub case: Option<String>,
    /// `problem` (`"dynamics"` means the timesteps are times).
    pub problem: Option<String>,
    /// `dimension`.
    pub dimension: Option<usize>,
}

/// One point-data array of a frame, as floats.
#[derive(Clone, Debug, PartialEq)]
pub struct PointField {
    /// Array name.
    pub name: String,
    /// Components per point.
    pub components: usize,
    /// Values, point-major.
    pub values: Vec<f64>,
}

/// A frame read back: point positions (padded to 3D) and point data.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameData {
    /// Point positions.
    pub points: Vec<[f64; 3]>,
    /// Point-data arrays in the order of the file.
    pub fields: Vec<PointField>,
}

impl FrameData {
    /// The array called `name`.
    pub fn field(&self, name: &str) -> Option<&PointField> {
        self.fields.iter().find(|f| f.name == name)
    }
}

/// A history table (`energy.csv`, `probes.csv`): times and the named columns.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct History {
    /// Column `time`.
    pub time: Vec<f64>,
    /// The other columns except `step`, `(name, values)`.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl History {
    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// The `.pvd` series of `directory`: its only one, or the one named after `case` when there
/// are several.
pub fn find_series(directory: &Path, case: Option<&str>) -> anyhow::Result<SeriesFile> {
    if !directory.is_dir() {
        return Err(InputError::file(directory, "no such directory").into());
    }
    let entries = std::fs::read_dir(directory)
        .map_err(|e| InputError::file(directory, format!("cannot list: {e}")))?;
    let mut found: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "pvd") && p.is_file())
        .collect();
    found.sort();
    let path = match found.len() {
        0 => {
            return Err(InputError::file(
                directory,
                "no .pvd series here (an output directory of `nodal run` has one)",
            )
            .into())
        }
        1 => found.remove(0),
        _ => {
            let named = case.map(|c| directory.join(format!("{c}.pvd")));
            match named.filter(|p| found.contains(p)) {
                Some(p) => p,
                None => {
                    let names: Vec<String> = found.iter().map(|p| file_name(p)).collect();
                    return Err(InputError::file(
                        directory,
                        format!(
                            "several .pvd series ({}) and no summary.json to choose",
                            names.join(", ")
                        ),
                    )
                    .into());
                }
            }
        }
    };
    read_series(&path)
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Reads a `.pvd` collection: the `timestep` and `file` of every `DataSet`, frame paths made
/// relative to the folder of the `.pvd`.
pub fn read_series(path: &Path) -> anyhow::Result<SeriesFile> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::file(path, format!("cannot read: {e}")))?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let mut frames = Vec::new();
    for tag in text.split("<DataSet").skip(1) {
        let tag = tag.split('>').next().unwrap_or("");
        let file = attribute(tag, "file")
            .ok_or_else(|| InputError::file(path, "a DataSet without a file attribute"))?;
        let time = match attribute(tag, "timestep") {
            None => frames.len() as f64,
            Some(t) => t
                .trim()
                .parse()
                .map_err(|_| InputError::file(path, format!("timestep \"{t}\" is not a number")))?,
        };
        frames.push((time, folder.join(file)));
    }
    if frames.is_empty() {
        return Err(InputError::file(path, "the series lists no frame").into());
    }
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(SeriesFile {
        path: path.to_path_buf(),
        name,
        frames,
    })
}

/// The value of the XML attribute `name` in the inside of a tag, entities decoded.
fn attribute(tag: &str, name: &str) -> Option<String> {
    let mut rest = tag;
    while let Some(at) = rest.find(name) {
        let before = rest[..at].chars().next_back();
        let after = rest[at + name.len()..].trim_start();
        rest = &rest[at + name.len()..];
        if !before.is_none_or(char::is_whitespace) {
            continue;
        }
        let Some(value) = after.strip_prefix('=') else {
            continue;
        };
        let value = value.trim_start();
        let quote = value.chars().next()?;
        if quote != '"' && quote != '\'' {
            return None;
        }
        let end = value[1..].find(quote)?;
        let raw = &value[1..1 + end];
        return Some(
            raw.replace("&quot;", "\"")
                .replace("&apos;", "'")
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&"),
        );
    }
    None
}

/// Reads a `.vtp` frame with vtkio: positions and point data as floats.
pub fn read_frame(path: &Path) -> anyhow::Result<FrameData> {
    if !path.is_file() {
        return Err(InputError::file(path, "the frame listed in the series is missing").into());
    }
    let vtk = Vtk::import(path)
        .map_err(|e| InputError::file(path, format!("cannot read the VTK frame: {e}")))?;
    let not_points =
        |what: &str| InputError::file(path, format!("expected inline PolyData, found {what}"));
    let piece = match vtk.data {
        DataSet::PolyData { mut pieces, .. } if !pieces.is_empty() => match pieces.remove(0) {
            Piece::Inline(piece) => *piece,
            _ => return Err(not_points("a piece in another file").into()),
        },
        DataSet::PolyData { .. } => return Err(not_points("no piece").into()),
        _ => return Err(not_points("another data set type").into()),
    };
    let xyz: Vec<f64> = piece
        .points
        .cast_into()
        .ok_or_else(|| InputError::file(path, "point coordinates are not numbers"))?;
    let points: Vec<[f64; 3]> = xyz.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    let mut fields = Vec::new();
    for attribute in piece.data.point {
        let Attribute::DataArray(array) = attribute else {
            continue;
        };
        let components = array.num_comp().max(1);
        let Some(values) = array.data.cast_into::<f64>() else {
            continue;
        };
        if values.len() != components * points.len() {
            return Err(InputError::file(
                path,
                format!(
                    "point array {} has {} values for {} points",
                    array.name,
                    values.len(),
                    points.len()
                ),
            )
            .into());
        }
        fields.push(PointField {
            name: array.name,
            components,
            values,
        });
    }
    Ok(FrameData { points, fields })
}

/// Reads a history table (`energy.csv`, `probes.csv`): a header row (with `time`), then rows of numbers.
pub fn read_history(path: &Path) -> anyhow::Result<History> {
    let bad = |m: String| anyhow!(InputError::file(path, m));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| bad(format!("cannot read: {e}")))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| bad(format!("cannot read the header: {e}")))?
        .iter()
        .map(String::from)
        .collect();
    let time_column = header
        .iter()
        .position(|h| h == "time")
        .ok_or_else(|| bad("no time column".into()))?;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(format!("row {}: {e}", k + 2)))?;
        let row: Result<Vec<f64>, _> = record.iter().map(str::parse::<f64>).collect();
        rows.push(row.map_err(|_| bad(format!("row {}: not a row of numbers", k + 2)))?);
    }
    let column = |c: usize| rows.iter().map(|r| r[c]).collect::<Vec<f64>>();
    Ok(History {
        time: column(time_column),
        columns: header
            .iter()
            .enumerate()
            .filter(|&(c, h)| c != time_column && h != "step")
            .map(|(c, h)| (h.clone(), column(c)))
            .collect(),
    })
}

/// What `directory/summary.json` says, or nothing when it is missing or unreadable.
pub fn run_info(directory: &Path) -> RunInfo {
    let Ok(text) = std::fs::read_to_string(directory.join("summary.json")) else {
        return RunInfo::default();
    };
    let Ok(json) = serde_json::from_str::<serde_json::Value>(&text) else {
        return RunInfo::default();
    };
    RunInfo {
        case: json["case"].as_str().map(String::from),
        problem: json["problem"].as_str().map(String::from),
        dimension: json["dimension"].as_u64().map(|d| d as usize),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::series::Series;
    use crate::io::vtk::{write_frame, Field};

    #[test]
    fn attributes_in_any_order_and_quote() {
        let tag = r#" timestep="0.5" group="" part="0" file="a_0001.vtp"/"#;
        assert_eq!(attribute(tag, "file").as_deref(), Some("a_0001.vtp"));
        assert_eq!(attribute(tag, "timestep").as_deref(), Some("0.5"));
        assert_eq!(
            attribute(" file = 'x&amp;y.vtp' ", "file").as_deref(),
            Some("x&y.vtp")
        );
        assert_eq!(attribute(" myfile=\"no\" ", "file"), None);
        assert_eq!(attribute(" part=\"0\" ", "file"), None);
    }

    #[test]
    fn a_written_series_reads_back() {
        let dir = tempfile::tempdir().unwrap();
        let mut series = Series::new(dir.path(), "case");
        for k in 0..2 {
            let file = format!("case_{k:04}.vtp");
            write_frame(
                &dir.path().join(&file),
                "case",
                vec![0.0, 0.0, 0.0, 1.0, 2.0, 0.0],
                vec![
                    Field::count("node_id", vec![0, 1]),
                    Field::scalar("s", vec![1.5, -2.0 * f64::from(k)]),
                    Field::vector::<2>("u", &[[1.0, 2.0].into(), [3.0, 4.0].into()]),
                    Field::flag("boundary", vec![1, 0]),
                ],
            )
            .unwrap();
            series.push(0.25 * f64::from(k), &file).unwrap();
        }
        let read = find_series(dir.path(), None).unwrap();
        assert_eq!(read.name, "case");
        assert_eq!(read.frames.len(), 2);
        assert_eq!(read.frames[1].0, 0.25);
        let frame = read_frame(&read.frames[1].1).unwrap();
        assert_eq!(frame.points, vec![[0.0; 3], [1.0, 2.0, 0.0]]);
        let names: Vec<&str> = frame.fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["node_id", "s", "u", "boundary"]);
        assert_eq!(frame.field("s").unwrap().values, vec![1.5, -2.0]);
        let u = frame.field("u").unwrap();
        assert_eq!(u.components, 3);
        assert_eq!(u.values, vec![1.0, 2.0, 0.0, 3.0, 4.0, 0.0]);
        assert_eq!(frame.field("node_id").unwrap().values, vec![0.0, 1.0]);
    }

    #[test]
    fn missing_and_empty_directories_are_input_errors() {
        let dir = tempfile::tempdir().unwrap();
        for path in [dir.path().to_path_buf(), dir.path().join("nothing")] {
            let e = find_series(&path, None).unwrap_err();
            assert_eq!(crate::error::exit_status(&e), 2);
            assert!(e.to_string().contains(&path.display().to_string()), "{e}");
        }
    }

    #[test]
    fn energy_columns_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("energy.csv");
        std::fs::write(&path, "step,time,kinetic,total\n0,0,1,1\n5,0.1,0.5,1\n").unwrap();
        let e = read_history(&path).unwrap();
        assert_eq!(e.time, vec![0.0, 0.1]);
        assert_eq!(e.column("kinetic"), Some(&[1.0, 0.5][..]));
        assert_eq!(e.column("step"), None);
        std::fs::write(&path, "step,time\n0,zero\n").unwrap();
        let err = read_history(&path).unwrap_err();
        assert_eq!(crate::error::exit_status(&err), 2);
        assert!(err.to_string().contains("row 2"), "{err}");
    }
}
