//! The pictures a dynamics run leaves in its folder: `energy.png` (the energy accounts against
//! time) and `probes.png` (the probes' displacements, velocities, stresses and Jacobians
//! against time, a panel each), drawn from `energy.csv` and `probes.csv` as written.

use std::path::{Path, PathBuf};

use anyhow::Context;
use plotters::prelude::*;

use super::energy::draw_energy;
use super::history::{draw_history, Curve, PANEL_HEIGHT};
use super::read::{read_history, History};
use super::{titled_png, PALETTE};
use crate::io::atomic::write_atomic;

/// Width of the pictures in pixels, that of `nodal plot`.
const WIDTH: u32 = super::command::PLOT_WIDTH;

/// Draws `energy.png` and, with a `probes.csv`, `probes.png` in `directory` from its tables
/// (those of fewer than two rows are skipped); the files written.
pub fn write_run_pictures(directory: &Path, case: &str) -> anyhow::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let energy_file = directory.join("energy.csv");
    if let Some(history) = usable(&energy_file)? {
        let out = directory.join("energy.png");
        let bytes = picture(&format!("{case} — energies"), 1, |area, _| {
            draw_energy(area, &history, None)
        })
        .with_context(|| format!("{}: cannot draw", out.display()))?;
        write_atomic(&out, &bytes).with_context(|| format!("{}: cannot write", out.display()))?;
        written.push(out);
    }
    let probes_file = directory.join("probes.csv");
    if let Some(history) = usable(&probes_file)? {
        let out = directory.join("probes.png");
        let panels = probe_panels(&history);
        let bytes = picture(&format!("{case} — probes"), panels.len(), |area, k| {
            let (quantity, columns) = &panels[k];
            let curves: Vec<Curve> = columns
                .iter()
                .enumerate()
                .map(|(c, (label, values))| Curve {
                    label: label.clone(),
                    colour: PALETTE[c % PALETTE.len()],
                    width: 2,
                    values,
                })
                .collect();
            draw_history(area, &history.time, &curves, quantity, None)
        })
        .with_context(|| format!("{}: cannot draw", out.display()))?;
        write_atomic(&out, &bytes).with_context(|| format!("{}: cannot write", out.display()))?;
        written.push(out);
    }
    Ok(written)
}

/// The table at `path` when it exists and has at least two rows.
fn usable(path: &Path) -> anyhow::Result<Option<History>> {
    if !path.is_file() {
        return Ok(None);
    }
    Ok(Some(read_history(path)?).filter(|h| h.time.len() >= 2))
}

/// One panel of `probes.png`: the quantity on its y axis and its columns `(name, values)`.
type Panel<'a> = (String, Vec<(String, &'a [f64])>);

/// The panel of a probe column: `<probe>_u<axis>` displacement, `<probe>_v<axis>` velocity,
/// `<probe>_stress_<ij>` and `<probe>_von_mises` stress, `<probe>_jacobian` the Jacobian.
fn panel_of(column: &str) -> &str {
    let suffix = column.rsplit('_').next().unwrap_or(column);
    let axis =
        |q: char| suffix.len() == 2 && suffix.starts_with(q) && suffix.ends_with(['x', 'y', 'z']);
    if column.ends_with("_von_mises") || column.rsplit('_').nth(1) == Some("stress") {
        "stress"
    } else if column.ends_with("_jacobian") {
        "jacobian"
    } else if axis('u') {
        "displacement"
    } else if axis('v') {
        "velocity"
    } else {
        suffix
    }
}

/// The probe columns grouped by panel ([`panel_of`]), in the order they first appear.
fn probe_panels(history: &History) -> Vec<Panel<'_>> {
    let mut panels: Vec<Panel<'_>> = Vec::new();
    for (name, values) in &history.columns {
        let quantity = panel_of(name);
        match panels.iter_mut().find(|(q, _)| q == quantity) {
            Some((_, columns)) => columns.push((name.clone(), values)),
            None => panels.push((quantity.to_string(), vec![(name.clone(), values)])),
        }
    }
    panels
}

/// A PNG of `WIDTH` pixels: a title line over `panels` history panels, the `k`-th drawn by
/// `draw(area, k)`.
fn picture(
    title: &str,
    panels: usize,
    draw: impl Fn(&DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>, usize) -> anyhow::Result<()>,
) -> anyhow::Result<Vec<u8>> {
    let rows = panels.max(1);
    titled_png(title, WIDTH, PANEL_HEIGHT * rows as u32, |body| {
        for (k, area) in body.split_evenly((rows, 1)).iter().enumerate().take(panels) {
            draw(area, k)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::panel_of;

    #[test]
    fn probe_columns_go_to_their_panels() {
        for (column, panel) in [
            ("tip_ux", "displacement"),
            ("my_probe_vz", "velocity"),
            ("tip_stress_xy", "stress"),
            ("tip_von_mises", "stress"),
            ("tip_jacobian", "jacobian"),
            ("tip_other", "other"),
        ] {
            assert_eq!(panel_of(column), panel, "{column}");
        }
    }
}
