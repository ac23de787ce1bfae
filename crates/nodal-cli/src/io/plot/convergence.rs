//! `convergence.png`: a log–log plot of error measures against the spacing `h` of a study.

use std::path::Path;

use anyhow::{anyhow, Context};
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;

use super::ticks::{decimal_axis, log_range, log_ticks, positive, tick_label};
use super::{encode_png, ensure_font, FONT, PALETTE};
use crate::io::atomic::write_atomic;

/// One curve of a convergence plot: an error measure against the spacing.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergenceSeries {
    /// Name of the measure, shown in the legend.
    pub label: String,
    /// Spacings `h`, one per run.
    pub spacing: Vec<f64>,
    /// The measure, one per run (pairs with `spacing` by index).
    pub error: Vec<f64>,
    /// Fitted log–log slope (observed order), shown in the legend as `label (slope 1.82)`.
    pub slope: Option<f64>,
}

/// Width of the image in pixels.
pub const WIDTH: u32 = 800;
/// Height of the image in pixels.
pub const HEIGHT: u32 = 600;

/// Legend: font size, width of the key area, inner margin (pixels).
const LEGEND_FONT: u32 = 16;
const LEGEND_KEY: u32 = 40;
const LEGEND_MARGIN: u32 = 12;
/// Half the length of the line in a legend key.
const KEY_HALF: i32 = 14;

/// A corner of the plotting area, for the legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Corner {
    UpperLeft,
    LowerRight,
    UpperRight,
    LowerLeft,
}

impl Corner {
    /// In order of preference when several are free.
    const ALL: [Corner; 4] = [
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::UpperRight,
        Corner::LowerLeft,
    ];

    fn position(self) -> SeriesLabelPosition {
        match self {
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
        }
    }
}

/// The corner of the plotting area `(x pixels, y pixels)` where a legend of `size` pixels
/// (placed 5 pixels in, as plotters does) covers the fewest of the `samples` (pixels on the
/// curves), the first of [`Corner::ALL`] on a tie.
fn legend_corner(
    (xs, ys): (std::ops::Range<i32>, std::ops::Range<i32>),
    (w, h): (i32, i32),
    samples: &[(i32, i32)],
) -> Corner {
    const INSET: i32 = 5;
    const CLEARANCE: i32 = 8;
    let covered = |corner: Corner| {
        let x0 = match corner {
            Corner::UpperLeft | Corner::LowerLeft => xs.start + INSET,
            Corner::UpperRight | Corner::LowerRight => xs.end - INSET - w,
        };
        let y0 = match corner {
            Corner::UpperLeft | Corner::UpperRight => ys.start + INSET,
            Corner::LowerLeft | Corner::LowerRight => ys.end - INSET - h,
        };
        let (x_in, y_in) = (
            x0 - CLEARANCE..=x0 + w + CLEARANCE,
            y0 - CLEARANCE..=y0 + h + CLEARANCE,
        );
        samples
            .iter()
            .filter(|(x, y)| x_in.contains(x) && y_in.contains(y))
            .count()
    };
    Corner::ALL
        .into_iter()
        .min_by_key(|&c| covered(c))
        .unwrap_or(Corner::UpperLeft)
}

/// Writes a log–log PNG ([`WIDTH`]×[`HEIGHT`]) of every series: markers joined by lines, a legend
/// entry `label (slope 1.82)` per series, x axis "spacing h", y axis `y_label`, title `title`.
///
/// The axis ranges come from the data with a margin. Pairs with a non-positive or non-finite
/// spacing or error are skipped; a series left with one point is drawn as a marker only, one
/// left with none is omitted (an empty plot is still written). The file is written atomically.
pub fn write_convergence_png(
    path: &Path,
    title: &str,
    y_label: &str,
    series: &[ConvergenceSeries],
) -> anyhow::Result<()> {
    let bytes = render_convergence_png(title, y_label, series)
        .with_context(|| format!("{}: cannot draw the plot", path.display()))?;
    write_atomic(path, &bytes).map_err(|e| anyhow!("{}: cannot write: {e}", path.display()))
}

/// The usable points of a series, sorted by spacing.
fn usable_points(s: &ConvergenceSeries) -> Vec<(f64, f64)> {
    let mut points: Vec<(f64, f64)> = s
        .spacing
        .iter()
        .zip(&s.error)
        .map(|(&h, &e)| (h, e))
        .filter(|&(h, e)| positive(h) && positive(e))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points
}

fn legend_label(s: &ConvergenceSeries) -> String {
    match s.slope {
        Some(k) if k.is_finite() => format!("{} (slope {k:.2})", s.label),
        _ => s.label.clone(),
    }
}

/// A series with the points it draws.
type Drawn<'a> = (&'a ConvergenceSeries, Vec<(f64, f64)>);

/// Draws the plot and returns the encoded PNG.
fn render_convergence_png(
    title: &str,
    y_label: &str,
    series: &[ConvergenceSeries],
) -> anyhow::Result<Vec<u8>> {
    ensure_font()?;
    let drawn: Vec<Drawn> = series
        .iter()
        .map(|s| (s, usable_points(s)))
        .filter(|(_, p)| !p.is_empty())
        .collect();
    let (x_lo, x_hi) = log_range(drawn.iter().flat_map(|(_, p)| p.iter().map(|q| q.0)));
    let (y_lo, y_hi) = log_range(drawn.iter().flat_map(|(_, p)| p.iter().map(|q| q.1)));
    let (x_major, x_minor) = log_ticks(x_lo, x_hi);
    let (y_major, y_minor) = log_ticks(y_lo, y_hi);
    let (x_decimal, y_decimal) = (decimal_axis(&x_major), decimal_axis(&y_major));

    let mut pixels = vec![255u8; (WIDTH * HEIGHT * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE)?;
        let x_axis = (x_lo..x_hi)
            .log_scale()
            .with_key_points(x_major)
            .with_light_points(x_minor);
        let y_axis = (y_lo..y_hi)
            .log_scale()
            .with_key_points(y_major)
            .with_light_points(y_minor);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 26))
            .margin_top(12)
            .margin_left(16)
            .margin_right(28)
            .margin_bottom(12)
            .x_label_area_size(56)
            .y_label_area_size(96)
            .build_cartesian_2d(x_axis, y_axis)?;
        let x_format = move |v: &f64| tick_label(*v, x_decimal);
        let y_format = move |v: &f64| tick_label(*v, y_decimal);
        chart
            .configure_mesh()
            .x_desc("spacing h")
            .y_desc(y_label)
            .x_label_formatter(&x_format)
            .y_label_formatter(&y_format)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .bold_line_style(RGBColor(200, 200, 200))
            .light_line_style(RGBColor(234, 234, 234))
            .axis_style(RGBColor(60, 60, 60))
            .draw()?;
        draw_curves(&mut chart, &drawn)?;
        if !drawn.is_empty() {
            draw_legend(&mut chart, &drawn)?;
        }
        root.present()?;
    }
    encode_png(&pixels, WIDTH, HEIGHT)
}

/// A chart of the bitmap backend with `f64` axes.
type Chart<'a, X, Y> = ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>;

/// Every series: a line through its points (from two points on), a marker per point and its
/// legend entry.
fn draw_curves<X, Y>(chart: &mut Chart<'_, X, Y>, drawn: &[Drawn]) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (i, (s, points)) in drawn.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let line = colour.stroke_width(2);
        if points.len() >= 2 {
            chart.draw_series(LineSeries::new(points.iter().copied(), line))?;
        }
        let fill = colour.filled();
        let label = legend_label(s);
        // Legend key: a short line through the marker; plotters anchors it at the key
        // area's left edge, so it is drawn from there.
        // A series drawn as a lone marker gets no line in its key either.
        let key_line = if points.len() >= 2 {
            line
        } else {
            TRANSPARENT.stroke_width(0)
        };
        let key = move |(x, y): (i32, i32)| {
            EmptyElement::at((x + KEY_HALF, y))
                + PathElement::new(vec![(-KEY_HALF, 0), (KEY_HALF, 0)], key_line)
        };
        // A distinct marker per series, so curves stay apart in grey print too.
        match (i / PALETTE.len() + i) % 4 {
            0 => chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 5, fill)))?
                .label(label)
                .legend(move |c| key(c) + Circle::new((0, 0), 5, fill)),
            1 => chart
                .draw_series(points.iter().map(|&p| TriangleMarker::new(p, 7, fill)))?
                .label(label)
                .legend(move |c| key(c) + TriangleMarker::new((0, 0), 7, fill)),
            2 => chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| EmptyElement::at(p) + Rectangle::new([(-5, -5), (5, 5)], fill)),
                )?
                .label(label)
                .legend(move |c| key(c) + Rectangle::new([(-5, -5), (5, 5)], fill)),
            _ => chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| Cross::new(p, 5, colour.stroke_width(3))),
                )?
                .label(label)
                .legend(move |c| key(c) + Cross::new((0, 0), 5, colour.stroke_width(3))),
        };
    }
    Ok(())
}

/// The legend, in the corner of the plotting area where it covers the fewest curve pixels.
fn draw_legend<X, Y>(chart: &mut Chart<'_, X, Y>, drawn: &[Drawn]) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let mut text = MultiLineText::<_, String>::new((0, 0), (FONT, LEGEND_FONT));
    for (s, _) in drawn {
        text.push_line(legend_label(s));
    }
    let (w, h) = text.estimate_dimension()?;
    let size = (
        w + LEGEND_KEY as i32 + 2 * LEGEND_MARGIN as i32,
        h + 2 * LEGEND_MARGIN as i32,
    );
    let mut samples = Vec::new();
    for (_, points) in drawn {
        samples.extend(points.iter().map(|p| chart.backend_coord(p)));
        for pair in points.windows(2) {
            let (a, b) = (chart.backend_coord(&pair[0]), chart.backend_coord(&pair[1]));
            samples.extend((1..24).map(|k| {
                let t = f64::from(k) / 24.0;
                (
                    a.0 + (t * f64::from(b.0 - a.0)) as i32,
                    a.1 + (t * f64::from(b.1 - a.1)) as i32,
                )
            }));
        }
    }
    let corner = legend_corner(chart.plotting_area().get_pixel_range(), size, &samples);
    chart
        .configure_series_labels()
        .position(corner.position())
        .margin(LEGEND_MARGIN)
        .legend_area_size(LEGEND_KEY)
        .label_font((FONT, LEGEND_FONT))
        .background_style(WHITE.mix(0.92))
        .border_style(RGBColor(120, 120, 120))
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::plot::test_support::decode;

    fn series(
        label: &str,
        spacing: &[f64],
        error: &[f64],
        slope: Option<f64>,
    ) -> ConvergenceSeries {
        ConvergenceSeries {
            label: label.to_string(),
            spacing: spacing.to_vec(),
            error: error.to_vec(),
            slope,
        }
    }

    fn two_series() -> Vec<ConvergenceSeries> {
        let h = [0.1, 0.05, 0.025, 0.0125];
        let second: Vec<f64> = h.iter().map(|h: &f64| 0.8 * h.powi(2)).collect();
        let first: Vec<f64> = h.iter().map(|h: &f64| 0.3 * h.powf(1.1)).collect();
        vec![
            series("L2 displacement", &h, &first, Some(1.1)),
            series("max |σ − σ_exact|", &h, &second, Some(2.0)),
        ]
    }

    fn has_colour(rgb: &[u8], c: RGBColor) -> bool {
        rgb.chunks_exact(3).any(|p| p == [c.0, c.1, c.2])
    }

    #[test]
    fn writes_a_png_of_the_expected_size_with_both_series() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("convergence.png");
        write_convergence_png(&path, "Patch test", "error", &two_series()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(&bytes[12..16], b"IHDR");
        assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), WIDTH);
        assert_eq!(
            u32::from_be_bytes(bytes[20..24].try_into().unwrap()),
            HEIGHT
        );
        let (w, h, rgb) = decode(&bytes);
        assert_eq!((w, h), (WIDTH, HEIGHT));
        // Not uniform: white background, dark text and both series' colours.
        assert!(rgb.chunks_exact(3).any(|p| p.iter().all(|&c| c < 100)));
        assert!(has_colour(&rgb, PALETTE[0]));
        assert!(has_colour(&rgb, PALETTE[1]));
        assert!(!has_colour(&rgb, PALETTE[2]));
        // Atomic: no temporary left beside it.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn bad_values_are_skipped_without_panic() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("convergence.png");
        let cases = vec![
            vec![],
            vec![series("empty", &[], &[], None)],
            vec![series(
                "all bad",
                &[0.0, -1.0, f64::NAN],
                &[1.0, 1.0, 1.0],
                Some(f64::NAN),
            )],
            vec![series("one point", &[0.1, 0.05], &[f64::NAN, 0.01], None)],
            vec![
                series("zeros", &[0.1, 0.05, 0.025], &[0.0, 0.0, 0.0], None),
                series(
                    "inf",
                    &[0.1, f64::INFINITY, 0.025],
                    &[1e-3, 1e-4, f64::INFINITY],
                    None,
                ),
                series(
                    "mismatched lengths",
                    &[0.1, 0.05, 0.025],
                    &[1e-2, 3e-3],
                    Some(1.7),
                ),
                series("same point", &[0.1, 0.1], &[1e-3, 1e-3], None),
            ],
        ];
        for case in cases {
            write_convergence_png(&path, "t", "e", &case).unwrap();
            let (w, h, _) = decode(&std::fs::read(&path).unwrap());
            assert_eq!((w, h), (WIDTH, HEIGHT));
        }
    }

    #[test]
    fn a_missing_folder_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no/such/folder/convergence.png");
        let err = write_convergence_png(&path, "t", "e", &two_series()).unwrap_err();
        assert!(err.to_string().contains("cannot write"), "{err}");
    }

    #[test]
    fn legend_shows_the_slope_with_two_decimals() {
        assert_eq!(
            legend_label(&series("L2", &[], &[], Some(1.8249))),
            "L2 (slope 1.82)"
        );
        assert_eq!(legend_label(&series("L2", &[], &[], None)), "L2");
        assert_eq!(legend_label(&series("L2", &[], &[], Some(f64::NAN))), "L2");
    }

    #[test]
    fn the_legend_goes_to_the_emptiest_corner() {
        let area = (0..600, 0..400);
        // Nothing drawn: the preferred corner.
        assert_eq!(
            legend_corner(area.clone(), (200, 80), &[]),
            Corner::UpperLeft
        );
        // A curve from lower left to upper right leaves the upper left free.
        let rising: Vec<(i32, i32)> = (0..600).map(|x| (x, 400 - 2 * x / 3)).collect();
        assert_eq!(
            legend_corner(area.clone(), (200, 80), &rising),
            Corner::UpperLeft
        );
        // A flat curve along the top sends it down, right first.
        let top: Vec<(i32, i32)> = (0..600).map(|x| (x, 30)).collect();
        assert_eq!(
            legend_corner(area.clone(), (200, 80), &top),
            Corner::LowerRight
        );
        // A curve falling to the right leaves the upper right and lower left free.
        let falling: Vec<(i32, i32)> = (0..600).map(|x| (x, 2 * x / 3)).collect();
        assert_eq!(legend_corner(area, (200, 80), &falling), Corner::UpperRight);
    }

    /// Writes a sample to `$NODAL_PLOT_SAMPLE` (default: the temporary folder's `conv.png`)
    /// to look at: `cargo test -p nodal-cli plot::convergence::tests::sample -- --ignored`.
    #[test]
    #[ignore = "writes a sample image outside a temporary folder"]
    fn sample() {
        let path = std::env::var_os("NODAL_PLOT_SAMPLE")
            .map(std::path::PathBuf::from)
            .unwrap_or_else(|| std::env::temp_dir().join("conv.png"));
        let mut all = two_series();
        let h = [0.1, 0.05, 0.025, 0.0125];
        let third: Vec<f64> = h.iter().map(|h: &f64| 2e-2 * h.powi(3)).collect();
        all.push(series("energy", &h, &third, Some(3.0)));
        write_convergence_png(&path, "Convergence: patch test (2D)", "error", &all).unwrap();
        eprintln!("wrote {}", path.display());
    }
}
