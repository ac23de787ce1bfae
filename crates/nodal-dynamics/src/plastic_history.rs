//! [`PlasticHistory`]: the plastic state of every particle of a body, as a step needs it.
//!
//! A step evaluates the forces at its new positions once, returning each particle from the
//! state it had at the start of the step (`committed`) to the one at those positions
//! (`current`). An evaluation that does not advance time (`dt = 0`: a restart, a viscosity
//! added) returns again from the same committed state, so it gives the same bits as the
//! evaluation that first reached those positions; a checkpoint keeps the committed states.

use rayon::prelude::*;

use crate::material::{Material, Tensor};
use crate::materials::Materials;
use crate::plasticity::PlasticState;

/// A particle's committed plastic state and the slot of its current one, in a plastic body.
pub type PlasticSlot<'a> = Option<(&'a PlasticState, &'a mut PlasticState)>;

/// Runs `node(i, output_i, slot_i)` over every particle in parallel, `slot_i` the plastic state
/// of particle `i` when the body is plastic (the formulations' per-particle stress pass).
pub fn for_each_particle<T, I, N>(plastic: Option<&mut PlasticHistory>, outputs: I, node: N)
where
    T: Send,
    I: IndexedParallelIterator<Item = T>,
    N: Fn(usize, T, PlasticSlot<'_>) + Sync + Send,
{
    match plastic {
        Some(history) => {
            let (committed, current) = history.split();
            outputs
                .zip(current.par_iter_mut())
                .enumerate()
                .for_each(|(i, (out, state))| node(i, out, Some((&committed[i], state))));
        }
        None => outputs.enumerate().for_each(|(i, out)| node(i, out, None)),
    }
}

/// `ψ` and `P` of `material` at `F`: returned from the committed state into the current one
/// of `slot` ([`Material::respond`]), or elastic without a slot.
pub fn respond<const D: usize>(
    material: &Material,
    f: &Tensor<D>,
    slot: PlasticSlot<'_>,
) -> (f64, Tensor<D>) {
    match slot {
        Some((committed, current)) => {
            let (energy, stress, state) = material.respond(f, committed);
            *current = state;
            (energy, stress)
        }
        None => material.energy_and_stress(f),
    }
}

/// The committed and current plastic states of a body's particles.
#[derive(Clone, Debug, PartialEq)]
pub struct PlasticHistory {
    committed: Vec<PlasticState>,
    current: Vec<PlasticState>,
}

impl PlasticHistory {
    /// Every particle in the virgin state, when some particle's material is plastic; `None`
    /// for an elastic body (which carries no plastic state).
    pub fn new(materials: &Materials) -> Option<Self> {
        let plastic = (0..materials.len()).any(|i| materials.at(i).plasticity.is_some());
        plastic.then(|| Self {
            committed: vec![PlasticState::default(); materials.len()],
            current: vec![PlasticState::default(); materials.len()],
        })
    }

    /// Starts a step: the current states become the committed ones.
    pub fn commit(&mut self) {
        std::mem::swap(&mut self.committed, &mut self.current);
    }

    /// The committed states (read) and the current ones (to write), for one evaluation.
    pub fn split(&mut self) -> (&[PlasticState], &mut [PlasticState]) {
        (&self.committed, &mut self.current)
    }

    /// The states at the positions of the last evaluation.
    pub fn current(&self) -> &[PlasticState] {
        &self.current
    }

    /// Splits the values of a formulation's checkpoint into its own and the plastic states at
    /// their end (all of them own for an elastic body).
    pub fn split_values<'v>(plastic: Option<&Self>, values: &'v [f64]) -> (&'v [f64], &'v [f64]) {
        let n = plastic.map_or(0, |p| p.committed.len() * PlasticState::VALUES);
        values.split_at(values.len().saturating_sub(n))
    }

    /// The committed states as numbers, [`PlasticState::VALUES`] per particle (what a
    /// checkpoint keeps).
    pub fn values(&self) -> Vec<f64> {
        let mut values = Vec::with_capacity(self.committed.len() * PlasticState::VALUES);
        for state in &self.committed {
            state.push_values(&mut values);
        }
        values
    }

    /// Restores [`values`](Self::values); the current states start equal to the committed ones
    /// until the next evaluation.
    ///
    /// # Panics
    /// If `values` does not hold [`PlasticState::VALUES`] numbers per particle.
    pub fn set_values(&mut self, values: &[f64]) {
        assert_eq!(
            values.len(),
            self.committed.len() * PlasticState::VALUES,
            "plastic state values per particle"
        );
        for (state, chunk) in self
            .committed
            .iter_mut()
            .zip(values.chunks_exact(PlasticState::VALUES))
        {
            *state = PlasticState::from_values(chunk);
        }
        self.current.clone_from(&self.committed);
    }
}
