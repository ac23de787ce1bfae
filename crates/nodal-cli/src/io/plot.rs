//! `convergence.png`: a log–log plot of error measures against the spacing `h` of a study.
//!
//! Drawn with `plotters`' bitmap backend and encoded with `png`, all pure Rust: text is rendered
//! by `ab_glyph` from DejaVu Sans, which the program embeds (`assets/DejaVuSans.ttf`, licence in
//! `assets/LICENSE-DejaVu.txt`), so no font or library of the system is needed.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, Context};
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use super::atomic::write_atomic;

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

/// The family the embedded font is registered under: plotters' default, so every text uses it.
const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Colour-blind-safe colours (Okabe–Ito, without the yellow that is unreadable on white).
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(230, 159, 0),   // orange
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
];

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

/// Registers the embedded font once per process.
fn ensure_font() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the embedded font cannot be read"))
    }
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

fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

fn legend_label(s: &ConvergenceSeries) -> String {
    match s.slope {
        Some(k) if k.is_finite() => format!("{} (slope {k:.2})", s.label),
        _ => s.label.clone(),
    }
}

/// Range of positive `values` widened by a margin in log space (at least 0.2 decade wide);
/// `0.1..1` without values.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.1, 1.0);
    }
    let (mut a, mut b) = (lo.log10(), hi.log10());
    if b - a < 0.2 {
        let mid = 0.5 * (a + b);
        a = mid - 0.1;
        b = mid + 0.1;
    }
    let pad = 0.07 * (b - a);
    (10f64.powf(a - pad), 10f64.powf(b + pad))
}

/// Values `m·10^e` in `[lo, hi]` for each mantissa `m` and every `step`-th exponent `e`.
fn ticks_with(lo: f64, hi: f64, mantissas: &[f64], step: i32) -> Vec<f64> {
    let first = lo.log10().floor() as i32 - 1;
    let last = hi.log10().ceil() as i32 + 1;
    let mut out = Vec::new();
    for e in (first..=last).filter(|e| e.rem_euclid(step) == 0) {
        for m in mantissas {
            let v = m * 10f64.powi(e);
            if v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9) {
                out.push(v);
            }
        }
    }
    out
}

/// Major (labelled) and minor tick values of a log axis over `[lo, hi]`: the coarsest of
/// decades, 1-2-5, 1…9 and halves that gives at least three labels, and the next finer set.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let ones = [1.0];
    let one_two_five = [1.0, 2.0, 5.0];
    let digits: Vec<f64> = (1..=9).map(f64::from).collect();
    let halves: Vec<f64> = (2..=19).map(|k| f64::from(k) * 0.5).collect();
    let tenths: Vec<f64> = (10..=99).map(|k| f64::from(k) * 0.1).collect();
    let decades = (hi / lo).log10();
    if decades > 7.0 {
        let step = (decades / 6.0).ceil() as i32;
        return (
            ticks_with(lo, hi, &ones, step),
            ticks_with(lo, hi, &ones, 1),
        );
    }
    let levels: [&[f64]; 5] = [&ones, &one_two_five, &digits, &halves, &tenths];
    for (i, level) in levels.iter().enumerate() {
        let major = ticks_with(lo, hi, level, 1);
        if major.len() >= 3 || i + 1 == levels.len() {
            let minor = match levels.get(i + 1) {
                // Decades get 2…9 as minor lines, not 1-2-5.
                Some(_) if i == 0 => ticks_with(lo, hi, &digits, 1),
                Some(finer) => ticks_with(lo, hi, finer, 1),
                None => Vec::new(),
            };
            return (major, minor);
        }
    }
    unreachable!("the last level always returns")
}

/// `v` rounded to three significant digits as (mantissa text without trailing zeros, exponent).
fn mantissa_exponent(v: f64) -> (String, i32) {
    let s = format!("{v:.2e}");
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let m = if m.contains('.') {
        m.trim_end_matches('0').trim_end_matches('.')
    } else {
        m
    };
    (m.to_string(), e.parse().unwrap_or(0))
}

fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// Whether an axis with these labelled ticks reads better in decimals than in powers of ten.
fn decimal_axis(ticks: &[f64]) -> bool {
    ticks.iter().all(|&v| (1e-3..1e4).contains(&v))
}

/// Tick label: `0.025` on a decimal axis, else `10⁻⁴` or `2.5×10⁻⁴`.
fn tick_label(v: f64, decimal: bool) -> String {
    if !positive(v) {
        return format!("{v}");
    }
    let (m, e) = mantissa_exponent(v);
    if decimal {
        let after_point = m.split_once('.').map_or(0, |(_, f)| f.len() as i32);
        let decimals = (after_point - e).max(0) as usize;
        let rounded: f64 = format!("{m}e{e}").parse().unwrap_or(v);
        format!("{rounded:.decimals$}")
    } else if m == "1" {
        format!("10{}", superscript(e))
    } else {
        format!("{m}×10{}", superscript(e))
    }
}

/// Draws the plot and returns the encoded PNG.
fn render_convergence_png(
    title: &str,
    y_label: &str,
    series: &[ConvergenceSeries],
) -> anyhow::Result<Vec<u8>> {
    ensure_font()?;
    let drawn: Vec<(&ConvergenceSeries, Vec<(f64, f64)>)> = series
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
                2 => {
                    chart
                        .draw_series(points.iter().map(|&p| {
                            EmptyElement::at(p) + Rectangle::new([(-5, -5), (5, 5)], fill)
                        }))?
                        .label(label)
                        .legend(move |c| key(c) + Rectangle::new([(-5, -5), (5, 5)], fill))
                }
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
        if !drawn.is_empty() {
            let mut text = MultiLineText::<_, String>::new((0, 0), (FONT, LEGEND_FONT));
            for (s, _) in &drawn {
                text.push_line(legend_label(s));
            }
            let (w, h) = text.estimate_dimension()?;
            let size = (
                w + LEGEND_KEY as i32 + 2 * LEGEND_MARGIN as i32,
                h + 2 * LEGEND_MARGIN as i32,
            );
            let mut samples = Vec::new();
            for (_, points) in &drawn {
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
        }
        root.present()?;
    }
    encode_png(&pixels)
}

/// Encodes an RGB buffer of [`WIDTH`]×[`HEIGHT`] as PNG.
fn encode_png(rgb: &[u8]) -> anyhow::Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, WIDTH, HEIGHT);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// Decodes a PNG into (width, height, RGB pixels).
    fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        buf.truncate(info.buffer_size());
        (info.width, info.height, buf)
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
    fn tick_labels_read_as_decimals_or_powers_of_ten() {
        assert_eq!(tick_label(0.025, true), "0.025");
        assert_eq!(tick_label(0.1, true), "0.1");
        assert_eq!(tick_label(2.0 * 10f64.powi(-2), true), "0.02");
        assert_eq!(tick_label(3.0 * 10f64.powi(-2), true), "0.03");
        assert_eq!(tick_label(200.0, true), "200");
        assert_eq!(tick_label(1e-4, false), "10⁻⁴");
        assert_eq!(tick_label(2.5e-7, false), "2.5×10⁻⁷");
        assert_eq!(tick_label(1e12, false), "10¹²");
        assert!(decimal_axis(&[0.01, 0.1, 1.0]));
        assert!(!decimal_axis(&[1e-4, 1e-3]));
    }

    #[test]
    fn log_ticks_give_at_least_three_labels() {
        for (lo, hi) in [
            (0.011, 0.11),
            (1e-9, 1e-2),
            (0.09, 0.11),
            (1e-30, 1e30),
            (3.0, 40.0),
        ] {
            let (major, minor) = log_ticks(lo, hi);
            assert!(major.len() >= 3, "{lo}..{hi}: {major:?}");
            assert!(major.len() <= 12, "{lo}..{hi}: {major:?}");
            for v in major.iter().chain(&minor) {
                assert!(*v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9));
            }
        }
        let (major, minor) = log_ticks(0.011, 0.11);
        assert_eq!(major.len(), 3); // 0.02, 0.05, 0.1
        assert_eq!(minor.len(), 9); // 0.02 … 0.09, 0.1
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

    #[test]
    fn ranges_have_a_margin_and_a_default() {
        let (lo, hi) = log_range([0.01, 0.1].into_iter());
        assert!(lo < 0.01 && hi > 0.1);
        let (lo, hi) = log_range([0.5].into_iter());
        assert!(lo < 0.5 && hi > 0.5);
        assert_eq!(log_range(std::iter::empty()), (0.1, 1.0));
    }

    /// Writes a sample to `$NODAL_PLOT_SAMPLE` (default: the temporary folder's `conv.png`)
    /// to look at: `cargo test -p nodal-cli plot::tests::sample -- --ignored`.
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
