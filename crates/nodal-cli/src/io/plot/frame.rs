//! The frame panel of `nodal plot`: particles as dots at their positions, coloured by a field,
//! on axes of equal scale, with a colour bar beside it.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::colour::ColourScale;
use super::ticks::{axis_exponent, exponent_suffix, linear_label, LinearAxis};
use super::FONT;

/// What the frame panel shows.
#[derive(Clone, Debug, PartialEq)]
pub struct FramePicture {
    /// Positions in the drawing plane.
    pub points: Vec<[f64; 2]>,
    /// Drawing order: indices of `points`, the farthest first (all of them).
    pub order: Vec<usize>,
    /// The field value of every point.
    pub values: Vec<f64>,
    /// The colour range (the field's range).
    pub scale: ColourScale,
    /// Names of the horizontal and vertical axes.
    pub axes: [String; 2],
    /// Particle spacing in length units: a dot is about this wide.
    pub spacing: f64,
    /// Name of the field, above the colour bar.
    pub field: String,
}

/// Width of the colour bar column (bar, tick labels and a margin).
const COLUMN: u32 = 170;
/// Margins and label areas of the particle chart.
const MARGIN: u32 = 14;
const TOP: u32 = 34;
const X_LABELS: u32 = 48;
const Y_LABELS: u32 = 76;
/// Plotting-area height bounds.
const MIN_PLOT: u32 = 180;
const MAX_PLOT: u32 = 620;
/// Width of the colour bar itself.
const BAR: i32 = 22;

/// Data rectangle of the points, `[x0, x1, y0, y1]`, widened by a spacing on every side.
fn bounds(picture: &FramePicture) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in &picture.points {
        if p[0].is_finite() && p[1].is_finite() {
            b = [
                b[0].min(p[0]),
                b[1].max(p[0]),
                b[2].min(p[1]),
                b[3].max(p[1]),
            ];
        }
    }
    if !b[0].is_finite() {
        return [0.0, 1.0, 0.0, 1.0];
    }
    let pad = if picture.spacing > 0.0 {
        picture.spacing
    } else {
        0.02 * (b[1] - b[0]).max(b[3] - b[2]).max(1e-12)
    };
    [b[0] - pad, b[1] + pad, b[2] - pad, b[3] + pad]
}

/// Height of a frame panel `width` pixels wide: the plotting area keeps the aspect ratio of
/// the points, within bounds (a flatter or taller picture is padded).
pub fn panel_height(picture: &FramePicture, width: u32) -> u32 {
    let [x0, x1, y0, y1] = bounds(picture);
    let plot_width = f64::from(width.saturating_sub(COLUMN + 2 * MARGIN + Y_LABELS));
    let plot = (plot_width * (y1 - y0) / (x1 - x0)).round();
    let plot = if plot.is_finite() {
        plot as u32
    } else {
        MIN_PLOT
    };
    plot.clamp(MIN_PLOT, MAX_PLOT) + TOP + MARGIN + X_LABELS
}

/// The data ranges that fill a plotting area of `(w, h)` pixels at equal scale on both axes,
/// centred on `bounds`.
fn equal_ranges(bounds: [f64; 4], (w, h): (u32, u32)) -> [f64; 4] {
    let [x0, x1, y0, y1] = bounds;
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let per_pixel = ((x1 - x0) / w).max((y1 - y0) / h);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (hx, hy) = (0.5 * per_pixel * w, 0.5 * per_pixel * h);
    [cx - hx, cx + hx, cy - hy, cy + hy]
}

/// The chart builder of the particle chart, so that measuring and drawing agree.
fn builder<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, Shift>,
) -> ChartBuilder<'a, 'b, BitMapBackend<'b>> {
    let mut b = ChartBuilder::on(area);
    b.margin_top(TOP)
        .margin_left(MARGIN)
        .margin_right(MARGIN)
        .margin_bottom(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS);
    b
}

/// Draws the frame panel on `area`: the particle chart on the left, the colour bar on the
/// right. Returns the pixel radius of the dots.
pub fn draw_frame(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    picture: &FramePicture,
) -> anyhow::Result<u32> {
    let (width, _) = area.dim_in_pixel();
    let (left, right) = area.split_horizontally(width.saturating_sub(COLUMN));
    // Measure the plotting area first, then choose ranges of equal scale for it.
    let size = builder(&left)
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)?
        .plotting_area()
        .dim_in_pixel();
    let [x0, x1, y0, y1] = equal_ranges(bounds(picture), size);
    let (x_axis, x_step) = LinearAxis::new(x0, x1, (size.0 / 90).max(3) as usize);
    let (y_axis, y_step) = LinearAxis::new(y0, y1, (size.1 / 60).max(3) as usize);
    let x_exp = axis_exponent(x0.abs().max(x1.abs()));
    let y_exp = axis_exponent(y0.abs().max(y1.abs()));
    let mut chart = builder(&left).build_cartesian_2d(x_axis, y_axis)?;
    let x_format = move |v: &f64| linear_label(*v, x_step, x_exp);
    let y_format = move |v: &f64| linear_label(*v, y_step, y_exp);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(format!("{}{}", picture.axes[0], exponent_suffix(x_exp)))
        .y_desc(format!("{}{}", picture.axes[1], exponent_suffix(y_exp)))
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .axis_style(RGBColor(60, 60, 60))
        .draw()?;
    let pixels_per_unit = f64::from(size.0.max(1)) / (x1 - x0);
    let radius = (0.5 * picture.spacing * pixels_per_unit)
        .round()
        .clamp(1.0, 12.0) as u32;
    chart.draw_series(picture.order.iter().map(|&i| {
        let [x, y] = picture.points[i];
        Circle::new(
            (x, y),
            radius,
            picture.scale.colour(picture.values[i]).filled(),
        )
    }))?;
    draw_colour_bar(&right, picture)?;
    Ok(radius)
}

/// The colour bar in `column`: the field name, a bar as tall as the particle chart, ticks.
fn draw_colour_bar(
    column: &DrawingArea<BitMapBackend<'_>, Shift>,
    picture: &FramePicture,
) -> anyhow::Result<()> {
    let ColourScale { lo, hi } = picture.scale;
    let exp = axis_exponent(lo.abs().max(hi.abs()));
    let (axis, step) = LinearAxis::new(lo, hi, 6);
    let (width, _) = column.dim_in_pixel();
    let mut bar = ChartBuilder::on(column)
        .margin_top(TOP)
        .margin_bottom(MARGIN + X_LABELS)
        .margin_left(8)
        .margin_right(width.saturating_sub(8 + BAR as u32 + 70))
        .right_y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, axis)?;
    let format = move |v: &f64| linear_label(*v, step, exp);
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&format)
        .label_style((FONT, 16))
        .axis_style(RGBColor(60, 60, 60))
        .draw()?;
    let slices = 200;
    bar.draw_series((0..slices).map(|k| {
        let (a, b) = (
            f64::from(k) / f64::from(slices),
            f64::from(k + 1) / f64::from(slices),
        );
        let value = lo + 0.5 * (a + b) * (hi - lo);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            picture.scale.colour(value).filled(),
        )
    }))?;
    let style = TextStyle::from((FONT, 16).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Bottom));
    column.draw_text(
        &format!("{}{}", picture.field, exponent_suffix(exp)),
        &style,
        (8, TOP as i32 - 8),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_ranges_keep_the_scale_and_the_centre() {
        let r = equal_ranges([0.0, 2.0, 0.0, 0.1], (400, 100));
        assert!(((r[1] - r[0]) / 400.0 - (r[3] - r[2]) / 100.0).abs() < 1e-15);
        assert!((r[0] - 0.0).abs() < 1e-15 && (r[1] - 2.0).abs() < 1e-15);
        assert!((0.5 * (r[2] + r[3]) - 0.05).abs() < 1e-15);
        let r = equal_ranges([0.0, 1.0, 0.0, 3.0], (300, 300));
        assert_eq!((r[2], r[3]), (0.0, 3.0));
        assert!((r[0] + 1.0).abs() < 1e-15 && (r[1] - 2.0).abs() < 1e-15);
    }
}
