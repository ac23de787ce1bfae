//! The energy panel of `nodal plot` for a dynamics run: kinetic, stored, external work (and
//! dissipated and plastic work, when there is any) and their total against time, from
//! `energy.csv`.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::history::{draw_history, Curve};
use super::read::History;
use super::PALETTE;

/// The curves drawn, `(column, legend label, colour, line width)`, in legend order.
const CURVES: [(&str, &str, RGBColor, u32); 6] = [
    ("kinetic", "kinetic", PALETTE[0], 2),
    ("stored", "stored", PALETTE[1], 2),
    ("external_work", "external work", PALETTE[2], 2),
    ("dissipated", "dissipated", PALETTE[3], 2),
    ("plastic_work", "plastic work", PALETTE[4], 2),
    ("total", "total", PALETTE[6], 3),
];

/// The curves of `history` that are drawn: every column of [`CURVES`] it has, but
/// `dissipated` and `plastic_work` only when they are not zero throughout (a zero external
/// work is kept: it says that nothing works on the body).
fn drawn(history: &History) -> Vec<(&'static str, RGBColor, u32, &[f64])> {
    CURVES
        .iter()
        .filter_map(|&(column, label, colour, width)| {
            let values = history.column(column)?;
            let silent = values.iter().all(|&v| v == 0.0);
            (!["dissipated", "plastic_work"].contains(&column) || !silent)
                .then_some((label, colour, width, values))
        })
        .collect()
}

/// Draws the energies of `history` on `area`, with a grey vertical line at `marker` (the time
/// of the frame shown above) and the legend in the right column.
pub fn draw_energy(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    history: &History,
    marker: Option<f64>,
) -> anyhow::Result<()> {
    let curves: Vec<Curve> = drawn(history)
        .into_iter()
        .map(|(label, colour, width, values)| Curve {
            label: label.to_string(),
            colour,
            width,
            values,
        })
        .collect();
    draw_history(area, &history.time, &curves, "energy", marker)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn silent_dissipation_is_left_out() {
        let history = History {
            time: vec![0.0, 1.0],
            columns: vec![
                ("kinetic".into(), vec![1.0, 0.0]),
                ("external_work".into(), vec![0.0, 0.0]),
                ("dissipated".into(), vec![0.0, 0.0]),
                ("total".into(), vec![1.0, 1.0]),
            ],
        };
        let labels: Vec<&str> = drawn(&history).iter().map(|c| c.0).collect();
        assert_eq!(labels, ["kinetic", "external work", "total"]);
    }
}
