//! [`Materials`]: the material of every particle, so that one run holds bodies of several
//! materials (a rubber ring on a steel block) or one body of several (a bonded bimaterial).
//!
//! The discrete energy stays a sum over particles, `E = Σ_i V_i ψ_{m(i)}(F_i) + E_hg`, each
//! particle `i` with the law of its material `m(i)`, so the forces remain its exact negative
//! gradient and the power balance holds as with one material. The hourglass control of a pair
//! takes the modulus of its row, `G_i = c_hg μ_{m(i)}`.

use crate::material::Material;

/// The materials a run's particles use and the entry of each particle.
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

    /// Particle `i` of `table[of[i]]`. The entries no particle uses are dropped (so they set
    /// neither the time step nor the contact's scale).
    ///
    /// # Panics
    /// If `table` is empty or an entry of `of` is not below its length.
    pub fn new(table: Vec<Material>, of: Vec<u32>) -> Self {
        assert!(!table.is_empty(), "at least one material");
        assert!(
            of.iter().all(|&m| (m as usize) < table.len()),
            "material indices within the table"
        );
        let mut used = vec![false; table.len()];
        for &m in &of {
            used[m as usize] = true;
        }
        if of.is_empty() {
            used[0] = true;
        }
        let mut renumbered = vec![0u32; table.len()];
        let mut kept = Vec::new();
        for (m, material) in table.into_iter().enumerate() {
            if used[m] {
                renumbered[m] = kept.len() as u32;
                kept.push(material);
            }
        }
        let of = of.into_iter().map(|m| renumbered[m as usize]).collect();
        Self { table: kept, of }
    }

    /// The material of particle `i`.
    pub fn at(&self, i: usize) -> &Material {
        &self.table[self.of[i] as usize]
    }

    /// The entry of every particle in the table of the materials in use (in the order of the
    /// table given to [`new`](Self::new)).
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

    /// The fastest dilatational wave speed of the materials in use, `max_m √((λ_m + 2μ_m)/ρ₀_m)`, which
    /// bounds the time step.
    pub fn wave_speed(&self) -> f64 {
        self.table
            .iter()
            .map(Material::wave_speed)
            .fold(0.0, f64::max)
    }

    /// The smallest shear modulus of the materials in use (the energy floor's scale).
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
        assert!((materials.softest_shear() - rubber.mu).abs() < 1e-6);
        // A material no particle uses is dropped: it sets neither the step nor the contact.
        let unused = Material::from_young_poisson(MaterialModel::NeoHookean, 1e3, 0.3, 1.0);
        let with_unused = Materials::new(vec![unused, rubber, steel], vec![1, 2, 2]);
        assert_eq!(with_unused.indices(), &[0, 1, 1]);
        assert_eq!(with_unused.at(0), &rubber);
        assert!((with_unused.softest_shear() - rubber.mu).abs() < 1e-6);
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
