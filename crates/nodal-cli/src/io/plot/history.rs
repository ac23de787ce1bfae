//! A panel of histories against time (the energies, the probes of a dynamics run), with its
//! legend in a right-hand column.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::colour::finite_range;
use super::ticks::{axis_exponent, exponent_suffix, linear_label, LinearAxis};
use super::FONT;

/// Height of a history panel in pixels.
pub const PANEL_HEIGHT: u32 = 300;
/// Width of the legend column: the same as the colour bar's, so both charts line up.
const COLUMN: u32 = 170;
const MARGIN: u32 = 14;
const TOP: u32 = 20;
const X_LABELS: u32 = 48;
const Y_LABELS: u32 = 76;

/// One curve: its legend label, colour, line width and values (one per time).
pub struct Curve<'a> {
    /// The legend label.
    pub label: String,
    /// The colour.
    pub colour: RGBColor,
    /// The line width in pixels.
    pub width: u32,
    /// The values, one per time.
    pub values: &'a [f64],
}

/// The y range of values spanning `[lo, hi]`: reaching to 0 when 0 is nearer to them than
/// their own spread (energies from rest; a Jacobian near 1 keeps its scale), a margin above,
/// and one unit about a constant.
fn y_range((lo, hi): (f64, f64)) -> (f64, f64) {
    let spread = hi - lo;
    let (lo, hi) = if lo > 0.0 && lo <= spread {
        (0.0, hi)
    } else if hi < 0.0 && -hi <= spread {
        (lo, 0.0)
    } else {
        (lo, hi)
    };
    if hi > lo {
        (lo, hi + 0.06 * (hi - lo))
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

/// Draws `curves` against `time` on `area`, the y axis called `quantity`, with a grey vertical
/// line at `marker` (the time of a frame shown with it) and the legend in the right column.
pub fn draw_history(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    time: &[f64],
    curves: &[Curve],
    quantity: &str,
    marker: Option<f64>,
) -> anyhow::Result<()> {
    let (width, _) = area.dim_in_pixel();
    let (left, right) = area.split_horizontally(width.saturating_sub(COLUMN));
    let (t0, t1) = finite_range(time).unwrap_or((0.0, 1.0));
    // The last row may precede the end of the run, where the frame can be.
    let t1 = marker.filter(|t| t.is_finite()).map_or(t1, |t| t1.max(t));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let all: Vec<f64> = curves
        .iter()
        .flat_map(|c| c.values.iter().copied())
        .collect();
    let (lo, hi) = y_range(finite_range(&all).unwrap_or((0.0, 1.0)));
    let (x_axis, x_step) = LinearAxis::new(t0, t1, 8);
    let (y_axis, y_step) = LinearAxis::new(lo, hi, 5);
    let x_exp = axis_exponent(t0.abs().max(t1.abs()));
    let y_exp = axis_exponent(lo.abs().max(hi.abs()));
    let mut chart = ChartBuilder::on(&left)
        .margin_top(TOP)
        .margin_left(MARGIN)
        .margin_right(MARGIN)
        .margin_bottom(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x_axis, y_axis)?;
    let x_format = move |v: &f64| linear_label(*v, x_step, x_exp);
    let y_format = move |v: &f64| linear_label(*v, y_step, y_exp);
    chart
        .configure_mesh()
        .x_desc(format!("time{}", exponent_suffix(x_exp)))
        .y_desc(format!("{quantity}{}", exponent_suffix(y_exp)))
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .bold_line_style(RGBColor(225, 225, 225))
        .axis_style(RGBColor(60, 60, 60))
        .draw()?;
    if let Some(t) = marker.filter(|t| (t0..=t1).contains(t)) {
        chart.draw_series(DashedLineSeries::new(
            [(t, lo), (t, hi)],
            6,
            4,
            RGBColor(130, 130, 130).stroke_width(2),
        ))?;
    }
    for c in curves {
        let points = time
            .iter()
            .zip(c.values)
            .filter(|(t, v)| t.is_finite() && v.is_finite())
            .map(|(&t, &v)| (t, v));
        chart.draw_series(LineSeries::new(points, c.colour.stroke_width(c.width)))?;
    }
    let top = TOP as i32;
    let style = TextStyle::from((FONT, 16).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (k, c) in curves.iter().enumerate() {
        let y = top + 14 + 26 * k as i32;
        right.draw(&PathElement::new(
            vec![(8, y), (40, y)],
            c.colour.stroke_width(c.width),
        ))?;
        right.draw_text(&c.label, &style, (48, y))?;
    }
    if marker.is_some() {
        let y = top + 14 + 26 * curves.len() as i32;
        right.draw(&PathElement::new(
            vec![(8, y), (18, y)],
            RGBColor(130, 130, 130).stroke_width(2),
        ))?;
        right.draw(&PathElement::new(
            vec![(28, y), (40, y)],
            RGBColor(130, 130, 130).stroke_width(2),
        ))?;
        right.draw_text("frame shown", &style, (48, y))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::y_range;

    #[test]
    fn the_y_range_reaches_zero_only_when_it_is_near() {
        assert_eq!(y_range((0.0, 1.0)), (0.0, 1.06));
        assert_eq!(y_range((0.5, 1.5)).0, 0.0);
        assert_eq!(y_range((0.9, 1.1)).0, 0.9);
        assert_eq!(y_range((-2.0, -1.5)).1, -1.5 + 0.06 * 0.5);
        assert_eq!(y_range((1.0, 1.0)), (0.5, 1.5));
    }
}
