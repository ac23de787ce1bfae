//! `[elasticity.sif]`: the metrics `energy_release_rate`, `sif` and `sif_normalized` of one
//! crack tip, by the θ method of `nodal_elliptic` (`docs/theory.md` §7).

use nalgebra::{Matrix2, SMatrix};
use nodal_core::Point;
use nodal_elliptic::{
    effective_modulus, energy_release_rate, stress_intensity, Material, ThetaField,
};

use crate::case::settings_crack::SifSettings;
use crate::io::summary::Metrics;

/// The in-plane block of a `D × D` tensor (`D = 2` is checked by the settings).
fn planar<const D: usize>(m: &SMatrix<f64, D, D>) -> Matrix2<f64> {
    Matrix2::from_fn(|r, c| m[(r, c)])
}

/// Inserts `energy_release_rate` (`G = Σ_i V_i [σ_i:(∇u_i ∇θ_i) − ½ σ_i:ε_i div θ_i]`),
/// `sif` (`K_I = sqrt(E' G)`) and, with a reference, `sif_normalized` (`K_I / reference`).
///
/// # Errors
/// A θ field or a modulus that the library refuses (3D model).
pub fn insert_sif_metrics<const D: usize>(
    metrics: &mut Metrics,
    sif: &SifSettings,
    material: &Material,
    points: &[Point<D>],
    volumes: &[f64],
    displacement_gradient: &[SMatrix<f64, D, D>],
    stress: &[SMatrix<f64, D, D>],
) -> anyhow::Result<()> {
    let theta = ThetaField::new(sif.tip, sif.direction, sif.radii.0, sif.radii.1)?;
    let modulus = effective_modulus(material)?;
    let points: Vec<Point<2>> = points.iter().map(|p| Point::from([p[0], p[1]])).collect();
    let grads: Vec<Matrix2<f64>> = displacement_gradient.iter().map(planar).collect();
    let stress: Vec<Matrix2<f64>> = stress.iter().map(planar).collect();
    let g = energy_release_rate(&points, volumes, &grads, &stress, &theta);
    let k = stress_intensity(modulus, g);
    metrics.insert("energy_release_rate".into(), g);
    metrics.insert("sif".into(), k);
    if let Some(reference) = sif.reference {
        metrics.insert("sif_normalized".into(), k / reference);
    }
    Ok(())
}
