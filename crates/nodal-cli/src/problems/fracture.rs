//! `[elasticity.sif]`: the metrics `energy_release_rate`, `sif` and `sif_normalized` of one
//! crack tip, by the θ method of `nodal_elliptic` (`docs/theory.md` §7).

use nodal_elliptic::{crack_tip, Discretisation, ElasticitySolution, Material, ThetaField};

use crate::case::settings_crack::SifSettings;
use crate::io::summary::Metrics;

/// Inserts `energy_release_rate` (`G = Σ_i V_i [σ_i:(∇u_i ∇θ_i) − ½ σ_i:ε_i div θ_i]`),
/// `sif` (`K_I = sqrt(E' G)`) and, with a reference, `sif_normalized` (`K_I / reference`) of
/// the tip of `sif`, by [`crack_tip`].
///
/// # Errors
/// A θ field or a modulus that the library refuses (3D model).
pub fn insert_sif_metrics<const D: usize>(
    metrics: &mut Metrics,
    sif: &SifSettings,
    material: &Material,
    disc: &Discretisation<'_, D>,
    solution: &ElasticitySolution<D>,
) -> anyhow::Result<()> {
    let theta = ThetaField::new(sif.tip, sif.direction, sif.radii.0, sif.radii.1)?;
    let tip = crack_tip(disc, material, solution, &theta)?;
    metrics.insert("energy_release_rate".into(), tip.energy_release_rate);
    metrics.insert("sif".into(), tip.stress_intensity);
    if let Some(reference) = sif.reference {
        metrics.insert("sif_normalized".into(), tip.stress_intensity / reference);
    }
    Ok(())
}
