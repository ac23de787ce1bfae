//! [`UpdatedReference`]: a total-Lagrangian body whose reference configuration is moved to the
//! current one whenever its stencils have stretched too far (`docs/theory.md` §6).
//!
//! Between two updates the body is total Lagrangian on the stencils of the last reference
//! positions `x^r`: `F_i = F^rel_i F^r_i`, `F^rel_i = Σ_j (x_j − x_i) ⊗ a^r_ij`, with `F^r_i` the
//! deformation reached at the update. The energy is
//! `E = Σ_i V⁰_i ψ_i(F_i) + ½ Σ_i G_i Σ_j w⁰_ij |r_ij|²`, `r_ij = x_j − x_i − ½ (F_i + F_j) ΔX⁰_ij`
//! (`ψ_i` and `G_i = c_hg μ_i` of the material of particle `i`), the hourglass control on the
//! pairs of the first configuration as in the updated Lagrangian, and the forces are its exact
//! negative gradient: with `c_ij = G_i w⁰_ij + G_j w⁰_ji` and
//! `S_i = (V⁰_i P_i − ½ Σ_j c_ij r_ij ⊗ ΔX⁰_ij) F^rᵀ_i` (`∂E/∂F^rel_i`),
//! `f_k = S_k Σ_j a^r_kj − Σ_j S_j a^r_jk + Σ_j c_kj r_kj`.
//! `F` is therefore the deformation of the cloud itself: it cannot drift from the geometry, and
//! the tension instability of operators rebuilt at every step (the particles clumping where
//! `σ W'' > 0`) has no stencil to act on between updates.
//!
//! An update happens when the largest Green strain of `F^rel`, `max_i ‖½ (F^relᵀ F^rel − I)‖_F`,
//! exceeds [`UpdatedReferenceOptions::update_strain`]: the stencils, the RSPH1 gradient and
//! the hourglass weights are rebuilt on the current positions, with volumes `J_i V⁰_i`, and
//! `F^r ← F`, the gradient corrected exactly to compatibility with the boundary vectors of the
//! first configuration carried by Nanson's formula, `cof(F_j) Γ⁰_j`, after their smallest
//! relative change that meets the geometric precondition
//! ([`fix_boundary_vectors`]: the nodal `F_j` carry them exactly only
//! under an affine deformation). `F` is continuous across an update (RSPH1
//! reproduces linear fields, so `F^rel` restarts at `I`), and so is the energy.
//!
//! The uniform pressure `P_u` acts on the volume the cloud measures,
//! `V_tot = Σ_i J^r_i det(F^rel_i) V⁰_i`: `f_k += P_u ∂V_tot/∂x_k − P_u cof(F_k) g⁰_k`, the seed's
//! force plus the same pressure from outside on the reference boundary vectors `g⁰_k` carried
//! by Nanson's formula, so that a stress-free body feels nothing. Its work is counted with the
//! external work.

use rayon::prelude::*;

use nodal_core::correction::{correct_exact, CorrectionInput};
use nodal_core::kernel::{Kernel, PairKernels};
use nodal_core::neighbours::{find_neighbours, SearchMethod};
use nodal_core::operator::{compatibility_vectors, reverse_pairs, Gradient, GradientKind};
use nodal_core::volume::fix_boundary_vectors;
use nodal_core::Point;

use nodal_core::neighbours::{Bodies, Neighbours};

use crate::body::Body;
use crate::formulation::Formulation;
use crate::material::Tensor;
use crate::materials::Materials;
use crate::plastic_history::{for_each_particle, respond, PlasticHistory};
use crate::plasticity::PlasticState;
use crate::tensor::{cofactor, determinant};
use crate::updated::gradient_rows;
use crate::updated::hourglass::HourglassControl;

/// Options of [`UpdatedReference`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdatedReferenceOptions {
    /// The Green strain of the stencils, `max_i ‖½ (F^relᵀ F^rel − I)‖_F`, beyond which the
    /// reference configuration moves to the current one.
    pub update_strain: f64,
    /// The uniform pressure `P_u` (pressure units; 0 turns it off).
    pub uniform_pressure: f64,
    /// The hourglass coefficient `c_hg` (`G_i = c_hg μ_i`, 0 turns the control off).
    pub hourglass: f64,
}

/// The updated-reference formulation of a cloud (module notes).
#[derive(Clone, Debug)]
pub struct UpdatedReference<const D: usize> {
    /// `X⁰`.
    original: Vec<Point<D>>,
    masses: Vec<f64>,
    /// `V⁰`.
    volumes: Vec<f64>,
    materials: Materials,
    /// The plastic states of a plastic body.
    plastic: Option<PlasticHistory>,
    kernel: Kernel<D>,
    options: UpdatedReferenceOptions,
    /// The stencils of the last reference configuration `x^r`, volumes `J^r_i V⁰_i`.
    body: Body<D>,
    /// `F^r`.
    prestretch: Vec<Tensor<D>>,
    /// The pairs of the first configuration and the hourglass control on them.
    first_pairs: Neighbours,
    /// The body of every particle (the connected components of the first stencils): a new
    /// reference joins no two bodies, whatever their distance.
    bodies: Bodies,
    hourglass: HourglassControl,
    /// `g⁰_k = V⁰_k Σ_j a⁰_kj − Σ_j V⁰_j a⁰_jk` of the first reference operators.
    boundary_drive: Vec<Point<D>>,
    /// Per particle, of the last evaluation: `F^rel_i`, and `F_i`, `S_i` and the stored energy.
    relative: Vec<Tensor<D>>,
    updated: Vec<(Tensor<D>, Tensor<D>, f64)>,
    deformation: Vec<Tensor<D>>,
    energy: Vec<f64>,
    force: Vec<Point<D>>,
    stabilisation_force: Vec<Point<D>>,
    /// The reference moves before the next step's forces.
    update_due: bool,
    /// Updates so far.
    pub updates: usize,
}

impl<const D: usize> UpdatedReference<D> {
    /// The formulation of `body` (its operators in the first configuration, exactly corrected
    /// as for the total Lagrangian), its particles of `materials`, with `kernel` for the
    /// stencils of later references.
    ///
    /// # Panics
    /// If the neighbour search fails (non-finite positions), or `materials` does not have one
    /// entry per particle.
    pub fn new(
        body: Body<D>,
        materials: Materials,
        kernel: Kernel<D>,
        options: UpdatedReferenceOptions,
    ) -> Self {
        let n = body.len();
        assert_eq!(materials.len(), n, "one material per particle");
        let reference = &body.reference;
        let boundary_drive =
            unit_pressure_forces(&body, |i| Tensor::<D>::identity() * body.volumes[i]);
        let first_pairs =
            find_neighbours(reference, kernel.support(), SearchMethod::CellList, true)
                .expect("finite reference positions");
        let kernels = PairKernels::new(reference, &first_pairs, &kernel);
        let mut a = Vec::new();
        gradient_rows(
            GradientKind::Rsph1,
            reference,
            &first_pairs,
            &kernels,
            &body.volumes,
            &mut a,
        );
        let hourglass = HourglassControl::new(
            &first_pairs,
            &reverse_pairs(&first_pairs),
            reference,
            &body.volumes,
            &body.masses,
            &kernels,
            &a,
            materials.hourglass_moduli(options.hourglass),
        );
        let bodies = Bodies::new(&first_pairs);
        Self {
            original: body.reference.clone(),
            masses: body.masses.clone(),
            volumes: body.volumes.clone(),
            plastic: PlasticHistory::new(&materials),
            materials,
            kernel,
            options,
            prestretch: vec![Tensor::<D>::identity(); n],
            bodies,
            first_pairs,
            hourglass,
            body,
            boundary_drive,
            relative: vec![Tensor::<D>::identity(); n],
            updated: vec![(Tensor::<D>::identity(), Tensor::<D>::zeros(), 0.0); n],
            deformation: vec![Tensor::<D>::identity(); n],
            energy: vec![0.0; n],
            force: vec![Point::<D>::zeros(); n],
            stabilisation_force: vec![Point::<D>::zeros(); n],
            update_due: false,
            updates: 0,
        }
    }

    /// Moves the reference configuration to `x` where the deformation is `deformation`:
    /// `F^r ← deformation`, the stencils and gradient rebuilt on `x` with volumes `J_i V⁰_i`,
    /// the gradient corrected to compatibility with the boundary vectors
    /// `Γ_j = −cof(F_j) g⁰_j`.
    fn update_reference(&mut self, x: &[Point<D>], deformation: Vec<Tensor<D>>) {
        let radius = self.kernel.support();
        let Ok(neighbours) = find_neighbours(x, radius, SearchMethod::CellList, true) else {
            return;
        };
        let neighbours = within_bodies(&neighbours, &self.bodies.of);
        let volumes: Vec<f64> = deformation
            .iter()
            .zip(&self.volumes)
            .map(|(f, v0)| determinant(f) * v0)
            .collect();
        let kernels = PairKernels::new(x, &neighbours, &self.kernel);
        let mut coefficients = Vec::new();
        gradient_rows(
            GradientKind::Rsph1,
            x,
            &neighbours,
            &kernels,
            &volumes,
            &mut coefficients,
        );
        let reverse = reverse_pairs(&neighbours);
        let mut gradient = Gradient { coefficients };
        let boundary: Vec<Point<D>> = deformation
            .iter()
            .zip(&self.boundary_drive)
            .map(|(f, g)| -(cofactor(f) * g))
            .collect();
        let boundary =
            fix_boundary_vectors(x, &boundary, &self.bodies.of, &self.bodies.sums(&volumes))
                .unwrap_or(boundary);
        let c = compatibility_vectors(&gradient, &neighbours, &reverse, &volumes, &boundary);
        let input = CorrectionInput::new(x, &neighbours, &kernels.value, &volumes, &gradient, &c);
        if let Ok(corrected) = correct_exact(&input, None) {
            gradient = corrected.gradient;
        }
        self.body = Body::new(
            x.to_vec(),
            neighbours,
            &reverse,
            gradient,
            &kernels.value,
            volumes,
            self.masses.clone(),
        );
        self.prestretch = deformation;
    }

    /// `max_i ‖½ (F^relᵀ F^rel − I)‖_F` of the last evaluation.
    fn stencil_strain(&self) -> f64 {
        self.relative
            .par_iter()
            .map(|f| ((f.transpose() * f - Tensor::<D>::identity()) * 0.5).norm())
            .reduce(|| 0.0, f64::max)
    }
}

/// `F^rel_i = Σ_j (x_j − x_i) ⊗ a^r_ij` on the stencils of `body` (difference form:
/// `Σ_j a^r_ij ⊗ ΔX^r_ij = I`).
fn relative_deformation<const D: usize>(body: &Body<D>, i: usize, x: &[Point<D>]) -> Tensor<D> {
    body.pairs(i).fold(Tensor::<D>::zeros(), |f, (k, j)| {
        f + (x[j] - x[i]) * body.gradient[k].transpose()
    })
}

/// The pairs of `neighbours` whose two particles belong to the same body.
fn within_bodies(neighbours: &Neighbours, body_of: &[u32]) -> Neighbours {
    let mut offsets = vec![0];
    let mut indices = Vec::with_capacity(neighbours.pair_count());
    for i in 0..neighbours.node_count() {
        let own = body_of[i];
        indices.extend(
            neighbours
                .neighbours(i)
                .iter()
                .filter(|&&j| body_of[j as usize] == own),
        );
        offsets.push(indices.len());
    }
    Neighbours::from_csr(offsets, indices).expect("a symmetric subset of symmetric lists")
}

/// `g_k = S_k Σ_j a_kj − Σ_j S_j a_jk` on the stencils of `body` with `S_i = unit(i)`: the force
/// of a unit pressure through the negative adjoint of the gradient.
fn unit_pressure_forces<const D: usize>(
    body: &Body<D>,
    unit: impl Fn(usize) -> Tensor<D> + Sync,
) -> Vec<Point<D>> {
    let conjugate: Vec<Tensor<D>> = (0..body.len()).into_par_iter().map(&unit).collect();
    (0..body.len())
        .into_par_iter()
        .map(|k| {
            body.pairs(k)
                .fold(conjugate[k] * body.gradient_sums[k], |g, (p, j)| {
                    g - conjugate[j] * body.gradient_reverse[p]
                })
        })
        .collect()
}

impl<const D: usize> Formulation<D> for UpdatedReference<D> {
    fn reference(&self) -> &[Point<D>] {
        &self.original
    }

    fn masses(&self) -> &[f64] {
        &self.masses
    }

    fn reference_volumes(&self) -> &[f64] {
        &self.volumes
    }

    fn materials(&self) -> &Materials {
        &self.materials
    }

    fn evaluate(&mut self, x: &[Point<D>], _v: &[Point<D>], dt: f64) {
        if dt > 0.0 {
            if let Some(plastic) = &mut self.plastic {
                plastic.commit();
            }
        }
        if dt > 0.0 && self.update_due {
            self.updates += 1;
            // F at the positions of the update, on the stencils it leaves: the F of the last
            // evaluation lags one step behind them.
            let deformation = (0..x.len())
                .into_par_iter()
                .map(|i| relative_deformation(&self.body, i, x) * self.prestretch[i])
                .collect();
            self.update_reference(x, deformation);
        }
        let (body, materials, hourglass, first) = (
            &self.body,
            &self.materials,
            &self.hourglass,
            &self.first_pairs,
        );
        let (original, volumes, prestretch) = (&self.original, &self.volumes, &self.prestretch);
        self.relative
            .par_iter_mut()
            .zip(self.deformation.par_iter_mut())
            .enumerate()
            .for_each(|(i, (relative, f))| {
                *relative = relative_deformation(body, i, x);
                *f = *relative * prestretch[i];
            });
        let deformation = &self.deformation;
        for_each_particle(
            self.plastic.as_mut(),
            self.updated.par_iter_mut(),
            |i, updated, slot| {
                let f = deformation[i];
                let (density, stress) = respond(materials.at(i), &f, slot);
                let (hourglass_conjugate, hourglass_energy) =
                    hourglass.stress_term(first, i, x, original, deformation);
                let conjugate =
                    (stress * volumes[i] - hourglass_conjugate) * prestretch[i].transpose();
                *updated = (f, conjugate, volumes[i] * density + 0.5 * hourglass_energy);
            },
        );
        let pressure = self.options.uniform_pressure;
        if pressure != 0.0 {
            let (relative, updated) = (&self.relative, &self.updated);
            // S_i = V^r_i cof(F^rel_i) = ∂V_tot/∂F^rel_i: g_k = −∂V_tot/∂x_k.
            let g = unit_pressure_forces(body, |i| cofactor(&relative[i]) * body.volumes[i]);
            let drive = &self.boundary_drive;
            self.stabilisation_force
                .par_iter_mut()
                .enumerate()
                .for_each(|(k, f)| {
                    *f = (cofactor(&updated[k].0) * drive[k] - g[k]) * pressure;
                });
        }
        let (body, updated, stabilisation) = (&self.body, &self.updated, &self.stabilisation_force);
        self.force
            .par_iter_mut()
            .enumerate()
            .for_each(|(k, force)| {
                let mut total = updated[k].1 * body.gradient_sums[k];
                for (p, j) in body.pairs(k) {
                    total -= updated[j].1 * body.gradient_reverse[p];
                }
                hourglass.add_force(first, k, &mut total, x, original, deformation);
                if pressure != 0.0 {
                    total += stabilisation[k];
                }
                *force = total;
            });
        for (e, u) in self.energy.iter_mut().zip(&self.updated) {
            *e = u.2;
        }
        self.update_due = self.stencil_strain() > self.options.update_strain;
    }

    fn forces(&self) -> &[Point<D>] {
        &self.force
    }

    fn energies(&self) -> &[f64] {
        &self.energy
    }

    fn deformation(&self) -> &[Tensor<D>] {
        &self.deformation
    }

    fn min_pair_distance(&self, x: &[Point<D>]) -> f64 {
        self.body.min_pair_distance_at(x)
    }

    fn hourglass_frequency(&self) -> f64 {
        self.hourglass.frequency
    }

    fn reference_updates(&self) -> Option<usize> {
        Some(self.updates)
    }

    fn nonconservative_forces(&self) -> Option<&[Point<D>]> {
        (self.options.uniform_pressure != 0.0).then_some(self.stabilisation_force.as_slice())
    }

    fn plastic_states(&self) -> Option<&[PlasticState]> {
        self.plastic.as_ref().map(PlasticHistory::current)
    }

    /// The updates so far, whether an update is due, then `x^r` and `F^r` (the reference's
    /// stencils are rebuilt from them on restore, as at the update), then the committed plastic
    /// states of a plastic body.
    fn state_variables(&self) -> Vec<f64> {
        let mut values = vec![self.updates as f64, f64::from(u8::from(self.update_due))];
        values.extend(self.body.reference.iter().flat_map(|x| x.iter().copied()));
        values.extend(self.prestretch.iter().flat_map(|f| f.iter().copied()));
        if let Some(plastic) = &self.plastic {
            values.extend(plastic.values());
        }
        values
    }

    /// Restores [`state_variables`](Formulation::state_variables).
    fn set_state_variables(&mut self, values: &[f64]) {
        let (values, plastic) = PlasticHistory::split_values(self.plastic.as_ref(), values);
        if let Some(history) = &mut self.plastic {
            history.set_values(plastic);
        }
        let n = self.original.len();
        if values.len() != 2 + n * (D + D * D) {
            return;
        }
        let (head, rest) = values.split_at(2);
        let (positions, deformation) = rest.split_at(n * D);
        self.updates = head[0] as usize;
        self.update_due = head[1] != 0.0;
        if self.updates > 0 {
            let x: Vec<Point<D>> = positions
                .chunks_exact(D)
                .map(Point::<D>::from_column_slice)
                .collect();
            let f = deformation
                .chunks_exact(D * D)
                .map(Tensor::<D>::from_column_slice)
                .collect();
            self.update_reference(&x, f);
        }
    }
}
