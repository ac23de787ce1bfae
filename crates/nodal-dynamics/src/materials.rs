//! [`Materials`]: the material of every particle, so that one run holds bodies of several
//! materials (a rubber ring on a steel block) or one body of several (a bonded bimaterial).
//!
//! The discrete energy stays a sum over particles, `E = Σ_i V_i ψ_{m(i)}(F_i) + E_hg`, each
//! particle `i` with the law of its material `m(i)`, so the forces remain its exact negative
//! gradient and the power balance holds as with one material. The hourglass control of a pair
//! takes the modulus of its row, `G_i = c_hg μ_{m(i)}`.

use crate::material::Material;

/// The distinct materials of a run and the entry of each particle.
#[derive(Clone, Debug, PartialEq)]
pub struct Materials {
    table: Vec<Material>,
    of: Vec<u32>,
}

impl Materials {
    /// Every one of `n` particles of `material`.
    pub fn uniform(material: Material, n: usize) -> Self {
        Self {
            table: vec![material],
            of: vec![0; n],
        }
    }

    /// Particle `i` of `table[of[i]]`.
    ///
    /// # Panics
    /// If `table` is empty or an entry of `of` is not below its length.
    pub fn new(table: Vec<Material>, of: Vec<u32>) -> Self {
        assert!(!table.is_empty(), "at least one material");
        assert!(
            of.iter().all(|&m| (m as usize) < table.len()),
            "material indices within the table"
        );
        Self { table, of }
    }

    /// The material of particle `i`.
    pub fn at(&self, i: usize) -> &Material {
        &self.table[self.of[i] as usize]
    }

    /// The distinct materials.
    pub fn table(&self) -> &[Material] {
        &self.table
    }

    /// The entry in [`table`](Self::table) of every particle.
    pub fn indices(&self) -> &[u32] {
        &self.of
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.of.len()
    }

    /// Whether there is no particle.
    pub fn is_empty(&self) -> bool {
        self.of.is_empty()
    }

    /// `m_i = ρ₀_{m(i)} V_i`.
    ///
    /// # Panics
    /// If `volumes` does not have one entry per particle.
    pub fn masses(&self, volumes: &[f64]) -> Vec<f64> {
        assert_eq!(volumes.len(), self.len(), "one volume per particle");
        volumes
            .iter()
            .enumerate()
            .map(|(i, v)| self.at(i).density * v)
            .collect()
    }

    /// The hourglass moduli `G_i = c_hg μ_{m(i)}`.
    pub fn hourglass_moduli(&self, hourglass: f64) -> Vec<f64> {
        (0..self.len()).map(|i| hourglass * self.at(i).mu).collect()
    }

    /// The fastest dilatational wave speed of the table, `max_m √((λ_m + 2μ_m)/ρ₀_m)`, which
    /// bounds the time step.
    pub fn wave_speed(&self) -> f64 {
        self.table
            .iter()
            .map(Material::wave_speed)
            .fold(0.0, f64::max)
    }

    /// The smallest Young's modulus of the table, `min_m μ_m (3λ_m + 2μ_m)/(λ_m + μ_m)`: the
    /// contact penalty's scale, that of the softer body (a penalty of the stiffer one would
    /// be stiffer than the soft body and set the time step).
    pub fn softest_young(&self) -> f64 {
        self.table
            .iter()
            .map(Material::young)
            .fold(f64::INFINITY, f64::min)
    }

    /// The smallest shear modulus of the table (the energy floor's scale).
    pub fn softest_shear(&self) -> f64 {
        self.table
            .iter()
            .map(|m| m.mu)
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::MaterialModel;

    #[test]
    fn each_particle_has_its_material_and_mass() {
        let rubber = Material::from_young_poisson(MaterialModel::NeoHookean, 1e6, 0.45, 1100.0);
        let steel = Material::from_young_poisson(MaterialModel::NeoHookean, 2e11, 0.3, 7800.0);
        let materials = Materials::new(vec![rubber, steel], vec![0, 1, 1]);
        assert_eq!(materials.at(1), &steel);
        assert_eq!(
            materials.masses(&[2.0, 1.0, 0.5]),
            vec![2200.0, 7800.0, 3900.0]
        );
        assert_eq!(materials.wave_speed(), steel.wave_speed());
        assert!((materials.softest_young() - 1e6).abs() < 1e-6);
        let moduli = materials.hourglass_moduli(0.1);
        assert_eq!(
            moduli,
            vec![0.1 * rubber.mu, 0.1 * steel.mu, 0.1 * steel.mu]
        );
    }

    #[test]
    #[should_panic(expected = "material indices")]
    fn an_index_past_the_table_is_refused() {
        let rubber = Material::from_young_poisson(MaterialModel::NeoHookean, 1e6, 0.45, 1100.0);
        Materials::new(vec![rubber], vec![0, 1]);
    }
}
