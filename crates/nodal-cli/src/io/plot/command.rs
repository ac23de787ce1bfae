//! `nodal plot DIR`: one frame of an output directory as a PNG — the particles at their
//! positions coloured by a point field, with a colour bar, and below them the energy history
//! of a dynamics run.

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::Context;

use super::colour::{finite_range, ColourScale};
use super::energy::draw_energy;
use super::frame::{draw_frame, panel_height, FramePicture};
use super::history::PANEL_HEIGHT;
use super::read::{find_series, read_frame, read_history, run_info, FrameData, PointField};
use super::titled_png;
use crate::error::InputError;
use crate::io::atomic::write_atomic;

/// Width of the picture in pixels.
pub const PLOT_WIDTH: u32 = 1000;
/// The arrays every frame carries, passed over when a default field is chosen.
const BOOKKEEPING: [&str; 4] = ["node_id", "volume", "neighbour_count", "boundary"];

/// Which frame of the series to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FrameChoice {
    /// The last frame.
    #[default]
    Last,
    /// The frame of largest displacement (the maximum of |u| over the particles).
    Peak,
    /// Frame `K` of the series, counted from 0 (as the frame files are numbered).
    Index(usize),
}

impl FromStr for FrameChoice {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "last" => Ok(Self::Last),
            "peak" => Ok(Self::Peak),
            k => k
                .parse()
                .map(Self::Index)
                .map_err(|_| format!("`{s}` is not a frame: give K (from 0), `last` or `peak`")),
        }
    }
}

impl fmt::Display for FrameChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Last => f.write_str("last"),
            Self::Peak => f.write_str("peak"),
            Self::Index(k) => write!(f, "{k}"),
        }
    }
}

/// What `nodal plot` draws and where.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// The output directory of a run (with its `.pvd` series).
    pub directory: PathBuf,
    /// The PNG to write; default `DIR/<series name>.png`.
    pub out: Option<PathBuf>,
    /// Point field to colour by (`name`, the magnitude for a vector, or `name.x|y|z`);
    /// default `von_mises`, else `displacement`, else the first scalar.
    pub field: Option<String>,
    /// The frame.
    pub frame: FrameChoice,
    /// Draw the energy history below the frame when `DIR/energy.csv` exists.
    pub energy: bool,
}

/// What `nodal plot` drew.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotReport {
    /// The PNG written.
    pub out: PathBuf,
    /// The frame file drawn.
    pub frame_file: PathBuf,
    /// Its index in the series (from 0) and the number of frames.
    pub frame: (usize, usize),
    /// Its time, for a dynamics run (the timestep in the `.pvd`).
    pub time: Option<f64>,
    /// The field, as labelled in the picture.
    pub field: String,
    /// The colour-bar range, which is the field's range over the frame.
    pub range: (f64, f64),
    /// The energy table drawn, if any.
    pub energy: Option<PathBuf>,
}

impl fmt::Display for PlotReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "wrote {}: {} (frame {} of 0–{}",
            self.out.display(),
            self.frame_file.display(),
            self.frame.0,
            self.frame.1.saturating_sub(1),
        )?;
        if let Some(t) = self.time {
            write!(f, ", t = {}", short(t))?;
        }
        write!(
            f,
            "), {} from {} to {}",
            self.field,
            short(self.range.0),
            short(self.range.1)
        )?;
        if let Some(e) = &self.energy {
            write!(f, ", with the energies of {}", e.display())?;
        }
        Ok(())
    }
}

/// `v` with four significant digits, without trailing zeros.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor();
    if !(-4.0..5.0).contains(&magnitude) {
        return format!("{v:.3e}");
    }
    let decimals = (3.0 - magnitude).max(0.0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Draws the chosen frame of `options.directory` (and its energies) and writes the PNG.
pub fn plot(options: &PlotOptions) -> anyhow::Result<PlotReport> {
    let directory = &options.directory;
    let info = run_info(directory);
    let series = find_series(directory, info.case.as_deref())?;
    let count = series.frames.len();
    let index = match options.frame {
        FrameChoice::Last => count - 1,
        FrameChoice::Index(k) if k < count => k,
        FrameChoice::Index(k) => {
            return Err(InputError::key(
                "--frame",
                format!(
                    "{k} is past the last frame, {}, of {}",
                    count - 1,
                    series.path.display()
                ),
            )
            .into())
        }
        FrameChoice::Peak => peak_frame(&series.frames)?,
    };
    let (time, frame_file) = series.frames[index].clone();
    let frame = read_frame(&frame_file)?;
    let (field, values) = choose_field(&frame, options.field.as_deref(), &frame_file)?;
    let dimension = info.dimension.unwrap_or_else(|| {
        if frame.points.iter().all(|p| p[2] == 0.0) {
            2
        } else {
            3
        }
    });
    let picture = picture(&frame, dimension, field.clone(), values);
    let energy_file = directory.join("energy.csv");
    let history = if options.energy && energy_file.is_file() {
        Some(read_history(&energy_file)?).filter(|h| h.time.len() >= 2)
    } else {
        None
    };
    let dynamics = info.problem.as_deref() == Some("dynamics");
    let case = info.case.unwrap_or_else(|| series.name.clone());
    let title = if dynamics {
        format!("{case} — {field} at t = {}", short(time))
    } else if count > 1 {
        format!("{case} — {field}, frame {index}")
    } else {
        format!("{case} — {field}")
    };
    let marker = dynamics.then_some(time);
    let bytes = render(&title, &picture, history.as_ref().map(|h| (h, marker)))
        .with_context(|| format!("{}: cannot draw the plot", frame_file.display()))?;
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| directory.join(format!("{}.png", series.name)));
    write_png(&out, &bytes)?;
    Ok(PlotReport {
        out,
        frame_file,
        frame: (index, count),
        time: marker,
        field,
        range: (picture.scale.lo, picture.scale.hi),
        energy: history.map(|_| energy_file),
    })
}

/// Writes `bytes` to `out` atomically, creating its folder.
fn write_png(out: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| InputError::file(parent, format!("cannot create: {e}")))?;
    }
    write_atomic(out, bytes).map_err(|e| InputError::file(out, format!("cannot write: {e}")))?;
    Ok(())
}

/// The frame of largest displacement: the first frame whose maximum |u| is the largest.
fn peak_frame(frames: &[(f64, PathBuf)]) -> anyhow::Result<usize> {
    let mut best = (0, f64::NEG_INFINITY);
    for (k, (_, path)) in frames.iter().enumerate() {
        let frame = read_frame(path)?;
        let u = frame.field("displacement").ok_or_else(|| {
            InputError::key(
                "--frame",
                format!(
                    "peak needs a displacement field, and {} has none",
                    path.display()
                ),
            )
        })?;
        let largest = magnitudes(u).into_iter().fold(f64::NEG_INFINITY, f64::max);
        if largest > best.1 {
            best = (k, largest);
        }
    }
    Ok(best.0)
}

/// The Euclidean norm of every tuple of `field`.
fn magnitudes(field: &PointField) -> Vec<f64> {
    field
        .values
        .chunks_exact(field.components)
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect()
}

/// The values to colour by and their label: the field asked for (`name`, `name.x|y|z`), or
/// `von_mises`, else `displacement`, else the first scalar other than the bookkeeping
/// arrays, else the first array. A vector gives its magnitude.
fn choose_field(
    frame: &FrameData,
    requested: Option<&str>,
    file: &Path,
) -> anyhow::Result<(String, Vec<f64>)> {
    let values = |f: &PointField| {
        if f.components == 1 {
            (f.name.clone(), f.values.clone())
        } else {
            (format!("|{}|", f.name), magnitudes(f))
        }
    };
    let Some(name) = requested else {
        let chosen = frame
            .field("von_mises")
            .or_else(|| frame.field("displacement"))
            .or_else(|| {
                frame
                    .fields
                    .iter()
                    .find(|f| f.components == 1 && !BOOKKEEPING.contains(&f.name.as_str()))
            })
            .or_else(|| frame.fields.first())
            .ok_or_else(|| InputError::file(file, "the frame has no point field to colour by"))?;
        return Ok(values(chosen));
    };
    if let Some(f) = frame.field(name) {
        return Ok(values(f));
    }
    if let Some((base, axis)) = name.rsplit_once('.') {
        let a = ["x", "y", "z"].iter().position(|&c| c == axis);
        if let (Some(f), Some(a)) = (frame.field(base), a) {
            if a < f.components && f.components > 1 {
                let v = f.values.iter().skip(a).step_by(f.components).copied();
                return Ok((name.to_string(), v.collect()));
            }
        }
    }
    let names: Vec<&str> = frame.fields.iter().map(|f| f.name.as_str()).collect();
    Err(InputError::key(
        "--field",
        format!(
            "no point field `{name}` in {} (it has {}; a vector also takes .x, .y or .z)",
            file.display(),
            names.join(", ")
        ),
    )
    .into())
}

/// The frame as seen in the drawing plane: x–y in 2D; in 3D the two axes of largest extent,
/// seen from the side the right-handed axes face, nearer particles drawn over farther ones.
fn picture(frame: &FrameData, dimension: usize, field: String, values: Vec<f64>) -> FramePicture {
    let names = ["x", "y", "z"];
    let (axes, depth) = if dimension < 3 {
        ([0, 1], None)
    } else {
        let extent = |a: usize| {
            let column: Vec<f64> = frame.points.iter().map(|p| p[a]).collect();
            finite_range(&column).map_or(0.0, |(lo, hi)| hi - lo)
        };
        let mut by_extent = [0, 1, 2];
        by_extent.sort_by(|&a, &b| extent(b).total_cmp(&extent(a)));
        let mut axes = [by_extent[0], by_extent[1]];
        axes.sort_unstable();
        (axes, Some(by_extent[2]))
    };
    let points: Vec<[f64; 2]> = frame
        .points
        .iter()
        .map(|p| [p[axes[0]], p[axes[1]]])
        .collect();
    let mut order: Vec<usize> = (0..points.len()).collect();
    if let Some(c) = depth {
        // (a, b, c) an even permutation of (x, y, z): the viewer is on the +c side.
        let sign = if (axes[0], axes[1]) == (0, 2) {
            -1.0
        } else {
            1.0
        };
        order.sort_by(|&i, &j| (sign * frame.points[i][c]).total_cmp(&(sign * frame.points[j][c])));
    }
    FramePicture {
        spacing: spacing(frame, dimension, &points),
        scale: ColourScale::of(&values),
        points,
        order,
        values,
        axes: [names[axes[0]].to_string(), names[axes[1]].to_string()],
        field,
    }
}

/// The particle spacing: the median of volume^(1/d) when the frame has volumes, else from
/// the area of the points' bounding box and their number.
fn spacing(frame: &FrameData, dimension: usize, points: &[[f64; 2]]) -> f64 {
    let d = dimension.clamp(1, 3) as i32;
    if let Some(volume) = frame.field("volume").filter(|v| v.components == 1) {
        let mut sides: Vec<f64> = volume
            .values
            .iter()
            .filter(|v| v.is_finite() && **v > 0.0)
            .map(|v| v.powf(1.0 / f64::from(d)))
            .collect();
        if !sides.is_empty() {
            sides.sort_by(f64::total_cmp);
            return sides[sides.len() / 2];
        }
    }
    let xs: Vec<f64> = points.iter().map(|p| p[0]).collect();
    let ys: Vec<f64> = points.iter().map(|p| p[1]).collect();
    match (finite_range(&xs), finite_range(&ys)) {
        (Some((x0, x1)), Some((y0, y1))) if !points.is_empty() => {
            ((x1 - x0) * (y1 - y0) / points.len() as f64).sqrt()
        }
        _ => 0.0,
    }
}

/// The picture: a title strip, the frame panel and, with a history, the energy panel.
fn render(
    title: &str,
    picture: &FramePicture,
    energy: Option<(&super::read::History, Option<f64>)>,
) -> anyhow::Result<Vec<u8>> {
    let frame_height = panel_height(picture, PLOT_WIDTH);
    let energy_height = if energy.is_some() { PANEL_HEIGHT } else { 0 };
    titled_png(title, PLOT_WIDTH, frame_height + energy_height, |body| {
        let (top, bottom) = body.split_vertically(frame_height);
        draw_frame(&top, picture)?;
        if let Some((history, marker)) = energy {
            draw_energy(&bottom, history, marker)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> FrameData {
        FrameData {
            points: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]],
            fields: vec![
                PointField {
                    name: "node_id".into(),
                    components: 1,
                    values: vec![0.0, 1.0, 2.0],
                },
                PointField {
                    name: "displacement".into(),
                    components: 3,
                    values: vec![3.0, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0],
                },
                PointField {
                    name: "u".into(),
                    components: 1,
                    values: vec![1.0, 2.0, 3.0],
                },
            ],
        }
    }

    #[test]
    fn frame_choices_parse() {
        assert_eq!("last".parse(), Ok(FrameChoice::Last));
        assert_eq!("peak".parse(), Ok(FrameChoice::Peak));
        assert_eq!("12".parse(), Ok(FrameChoice::Index(12)));
        assert!("-1".parse::<FrameChoice>().unwrap_err().contains("-1"));
        assert_eq!(FrameChoice::Index(3).to_string(), "3");
    }

    #[test]
    fn fields_by_name_component_and_default() {
        let f = frame();
        let file = Path::new("f.vtp");
        let (name, v) = choose_field(&f, None, file).unwrap();
        assert_eq!((name.as_str(), v), ("|displacement|", vec![5.0, 0.0, 1.0]));
        let (name, v) = choose_field(&f, Some("displacement.y"), file).unwrap();
        assert_eq!((name.as_str(), v), ("displacement.y", vec![4.0, 0.0, -1.0]));
        let (_, v) = choose_field(&f, Some("u"), file).unwrap();
        assert_eq!(v, vec![1.0, 2.0, 3.0]);
        for bad in ["nope", "u.x", "displacement.w"] {
            let e = choose_field(&f, Some(bad), file).unwrap_err();
            assert_eq!(crate::error::exit_status(&e), 2);
            let text = e.to_string();
            assert!(
                text.contains(&format!("`{bad}`")) && text.contains("f.vtp"),
                "{text}"
            );
        }
        let mut no_u = f.clone();
        no_u.fields.remove(1);
        assert_eq!(choose_field(&no_u, None, file).unwrap().0, "u");
    }

    #[test]
    fn three_dimensional_frames_show_the_two_widest_axes() {
        let f = FrameData {
            points: vec![[0.0, 0.0, 0.0], [1.0, 0.1, 3.0], [0.5, 0.05, 1.0]],
            fields: vec![],
        };
        let p = picture(&f, 3, "s".into(), vec![0.0; 3]);
        assert_eq!(p.axes, ["x".to_string(), "z".to_string()]);
        assert_eq!(p.points[1], [1.0, 3.0]);
        // Seen from −y: the smallest y is nearest, drawn last.
        assert_eq!(p.order, vec![1, 2, 0]);
        let p = picture(&frame(), 2, "s".into(), vec![0.0; 3]);
        assert_eq!(p.axes, ["x".to_string(), "y".to_string()]);
        assert_eq!(p.order, vec![0, 1, 2]);
    }

    #[test]
    fn short_numbers() {
        assert_eq!(short(0.0715), "0.0715");
        assert_eq!(short(1.0), "1");
        assert_eq!(short(41234.7), "41235");
        assert_eq!(short(2.5e-7), "2.500e-7");
        assert_eq!(short(-0.25), "-0.25");
    }
}
