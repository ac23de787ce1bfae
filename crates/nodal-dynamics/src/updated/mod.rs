//! [`UpdatedLagrangian`]: operators of the current configuration, the deformation gradient
//! integrated in time, and the uniform-pressure stabilisation (`docs/theory.md` §6).
//!
//! Every evaluation rebuilds the pair kernels and the gradient on the current positions (the
//! neighbour lists only when a particle has moved by half the skin since the last search).
//! Kinematics: `L_i = Σ_j (v_j − v_i) ⊗ a_ij`, `F_i ← (I − Δt L_i/2)⁻¹ (I + Δt L_i/2) F_i`.
//! Forces, the negative adjoint of the gradient with current volumes `V_i = J_i V⁰_i` and the
//! Cauchy stress `σ_i`: `f_k = V_k σ_k Σ_j a_kj − Σ_j V_j σ_j a_jk`, so that
//! `−Σ_k f_k·v_k = Σ_i V_i σ_i : L_i`, the rate of the stored energy `Σ_i V⁰_i ψ(F_i)`.
//!
//! The stabilisations are separate force terms, one file each: the hourglass control on the
//! reference pairs (`hourglass.rs`), the uniform pressure (`uniform_pressure.rs`) and, to compare
//! with, the Monaghan–Gray artificial stress (`artificial_stress.rs`).

mod artificial_stress;
mod geometry;
pub(crate) mod hourglass;
mod uniform_pressure;

pub use artificial_stress::tensile_part;

use rayon::prelude::*;

use nodal_core::kernel::Kernel;
use nodal_core::neighbours::{find_neighbours, Neighbours, SearchMethod};
use nodal_core::operator::{reverse_pairs, rsph1_row, sph_row, GradientKind, PairKernels, Stencil};
use nodal_core::Point;

use crate::formulation::Formulation;
use crate::material::Tensor;
use crate::materials::Materials;
use crate::plastic_history::{for_each_particle, respond, PlasticHistory};
use crate::plasticity::PlasticState;
use crate::tensor::{cofactor, determinant};
use artificial_stress::ArtificialStress;
use geometry::ReferenceStencils;
use hourglass::HourglassControl;
use uniform_pressure::{pressure_vectors, UniformPressure};

/// Options of [`UpdatedLagrangian`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdatedOptions {
    /// `"sph"` (`a_ij = V_j ∇W_ij`) or `"rsph1"` (Bonet–Lok corrected; a row whose moment
    /// matrix is singular falls back to SPH).
    pub gradient: GradientKind,
    /// Extra search radius over the support: lists are rebuilt when a particle has moved by
    /// half of it.
    pub skin: f64,
    /// The uniform pressure `P_u` (pressure units; 0 turns the stabilisation off).
    pub uniform_pressure: f64,
    /// Monaghan–Gray artificial stress `(ε, n)` (Gray, Monaghan & Swift 2001), the classical
    /// cure to compare with: `f_k += Σ_j V_k V_j (R_k + R_j) (W_kj / W(h))^n ∇W_kj`, with
    /// `R_i = −ε ⟨σ_i⟩₊` the tensile part of the Cauchy stress (its positive principal
    /// components), `h` the spacing.
    pub artificial_stress: Option<(f64, f64)>,
    /// The hourglass coefficient `c_hg`: the modulus of the control is `G_i = c_hg μ_i`, as in
    /// [`TotalLagrangian`](crate::TotalLagrangian) (0 turns the control off).
    pub hourglass: f64,
    /// The particle spacing `h` (of `W(h)` above).
    pub spacing: f64,
}

/// The updated-Lagrangian formulation of a cloud.
#[derive(Clone, Debug)]
pub struct UpdatedLagrangian<const D: usize> {
    reference: Vec<Point<D>>,
    masses: Vec<f64>,
    reference_volumes: Vec<f64>,
    materials: Materials,
    /// The plastic states of a plastic body.
    plastic: Option<PlasticHistory>,
    kernel: Kernel<D>,
    options: UpdatedOptions,
    /// `F_i` at the last accepted evaluation.
    deformation: Vec<Tensor<D>>,
    /// `F_i` before it, whose `J_i V⁰_i` are the volumes of the last gradient.
    previous_deformation: Vec<Tensor<D>>,
    /// The uniform pressure and its reference vectors `g⁰_k`.
    uniform_pressure: UniformPressure<D>,
    /// The hourglass control on the pairs of the reference configuration.
    hourglass: HourglassControl,
    /// The reference pairs and gradient, which measure the deformation of the cloud.
    reference_stencils: ReferenceStencils<D>,
    neighbours: Neighbours,
    reverse: Vec<usize>,
    searched_at: Vec<Point<D>>,
    /// Buffers of an evaluation, kept so a step does not reallocate its per-pair and
    /// per-particle arrays (only an index of row slices, and the artificial stress when on):
    /// the pair kernels at the current positions, the gradient `a_ij`, the volumes `J_i V⁰_i`,
    /// and per particle the updated `F_i`, `V_i σ_i` (with the hourglass term) and the stored
    /// energy.
    kernels: PairKernels<D>,
    coefficients: Vec<Point<D>>,
    volumes: Vec<f64>,
    updated: Vec<(Tensor<D>, Tensor<D>, f64)>,
    force: Vec<Point<D>>,
    /// `g_k` of the last evaluation (see [`pressure_vectors`]).
    unit_pressure_force: Vec<Point<D>>,
    stabilisation_force: Vec<Point<D>>,
    energy: Vec<f64>,
    /// Neighbour searches so far.
    pub searches: usize,
}

/// The gradient rows `a_ij` at positions `x` on `neighbours` with `kernels` and `volumes`, into
/// `a`: RSPH1 when asked and regular, SPH otherwise.
pub(crate) fn gradient_rows<const D: usize>(
    kind: GradientKind,
    x: &[Point<D>],
    neighbours: &Neighbours,
    kernels: &PairKernels<D>,
    volumes: &[f64],
    a: &mut Vec<Point<D>>,
) {
    a.resize(neighbours.pair_count(), Point::<D>::zeros());
    neighbours
        .rows_mut(a)
        .into_par_iter()
        .enumerate()
        .for_each(|(i, row)| {
            let stencil = Stencil::new(i, x, neighbours, kernels, volumes);
            let corrected = kind == GradientKind::Rsph1 && rsph1_row(&stencil, row).is_ok();
            if !corrected {
                sph_row(&stencil, row).expect("the SPH row cannot fail");
            }
        });
}

fn inverse<const D: usize>(a: &Tensor<D>) -> Tensor<D> {
    cofactor(a).transpose() / determinant(a)
}

impl<const D: usize> UpdatedLagrangian<D> {
    /// The formulation of particles at `reference` with volumes `V⁰_i`, of `materials`, with
    /// kernel (support `H`) and options.
    ///
    /// # Panics
    /// If the neighbour search fails (non-finite positions), or `materials` does not have one
    /// entry per particle.
    pub fn new(
        reference: Vec<Point<D>>,
        reference_volumes: Vec<f64>,
        materials: Materials,
        kernel: Kernel<D>,
        options: UpdatedOptions,
    ) -> Self {
        let n = reference.len();
        let masses = materials.masses(&reference_volumes);
        let radius = kernel.support() * (1.0 + options.skin);
        let neighbours = find_neighbours(&reference, radius, SearchMethod::CellList, true)
            .expect("finite reference positions");
        let reverse = reverse_pairs(&neighbours);
        let kernels = PairKernels::new(&reference, &neighbours, &kernel);
        let mut a = Vec::new();
        gradient_rows(
            options.gradient,
            &reference,
            &neighbours,
            &kernels,
            &reference_volumes,
            &mut a,
        );
        let mut reference_drive = vec![Point::<D>::zeros(); n];
        pressure_vectors(
            &neighbours,
            &reverse,
            &a,
            &reference_volumes,
            &mut reference_drive,
        );
        let hourglass = HourglassControl::new(
            &neighbours,
            &reverse,
            &reference,
            &reference_volumes,
            &masses,
            &kernels,
            &a,
            materials.hourglass_moduli(options.hourglass),
        );
        Self {
            searched_at: reference.clone(),
            reference_stencils: ReferenceStencils::new(neighbours.clone(), a),
            reference,
            masses,
            reference_volumes,
            plastic: PlasticHistory::new(&materials),
            materials,
            kernel,
            options,
            deformation: vec![Tensor::<D>::identity(); n],
            previous_deformation: vec![Tensor::<D>::identity(); n],
            uniform_pressure: UniformPressure {
                pressure: options.uniform_pressure,
                reference_drive,
            },
            hourglass,
            neighbours,
            reverse,
            kernels,
            coefficients: Vec::new(),
            volumes: Vec::new(),
            updated: vec![(Tensor::<D>::identity(), Tensor::<D>::zeros(), 0.0); n],
            force: vec![Point::<D>::zeros(); n],
            unit_pressure_force: vec![Point::<D>::zeros(); n],
            stabilisation_force: vec![Point::<D>::zeros(); n],
            energy: vec![0.0; n],
            searches: 1,
        }
    }

    fn refresh_neighbours(&mut self, x: &[Point<D>]) {
        let moved = x
            .par_iter()
            .zip(&self.searched_at)
            .map(|(a, b)| (a - b).norm())
            .reduce(|| 0.0, f64::max);
        if moved > 0.5 * self.options.skin * self.kernel.support() {
            let radius = self.kernel.support() * (1.0 + self.options.skin);
            if let Ok(neighbours) = find_neighbours(x, radius, SearchMethod::CellList, true) {
                self.reverse = reverse_pairs(&neighbours);
                self.neighbours = neighbours;
                self.searched_at.copy_from_slice(x);
                self.searches += 1;
            }
        }
    }
}

impl<const D: usize> Formulation<D> for UpdatedLagrangian<D> {
    fn reference(&self) -> &[Point<D>] {
        &self.reference
    }

    fn masses(&self) -> &[f64] {
        &self.masses
    }

    fn reference_volumes(&self) -> &[f64] {
        &self.reference_volumes
    }

    fn materials(&self) -> &Materials {
        &self.materials
    }

    fn evaluate(&mut self, x: &[Point<D>], v: &[Point<D>], dt: f64) {
        self.refresh_neighbours(x);
        if dt > 0.0 {
            self.previous_deformation.copy_from_slice(&self.deformation);
            if let Some(plastic) = &mut self.plastic {
                plastic.commit();
            }
        }
        self.kernels.update(x, &self.neighbours, &self.kernel);
        self.volumes.resize(x.len(), 0.0);
        self.volumes
            .par_iter_mut()
            .zip(&self.previous_deformation)
            .zip(&self.reference_volumes)
            .for_each(|((v, f), v0)| *v = determinant(f) * v0);
        gradient_rows(
            self.options.gradient,
            x,
            &self.neighbours,
            &self.kernels,
            &self.volumes,
            &mut self.coefficients,
        );
        let (kernels, volumes, a) = (&self.kernels, &self.volumes, &self.coefficients);
        let nb = &self.neighbours;
        let offsets = nb.offsets();
        let materials = &self.materials;
        let reference_volumes = &self.reference_volumes;
        let (hourglass, reference) = (&self.hourglass, &self.reference);
        let pairs = self.reference_stencils.pairs();
        if dt > 0.0 {
            // F_i of the last evaluation, advanced over the step by the midpoint rule on
            // `L_i = Σ_j (v_j − v_i) ⊗ a_ij`.
            self.deformation
                .par_iter_mut()
                .enumerate()
                .for_each(|(i, f)| {
                    let l = nb
                        .neighbours(i)
                        .iter()
                        .zip(&a[offsets[i]..])
                        .fold(Tensor::<D>::zeros(), |l, (&j, aij)| {
                            l + (v[j as usize] - v[i]) * aij.transpose()
                        });
                    let half = l * (0.5 * dt);
                    let identity = Tensor::<D>::identity();
                    *f = inverse(&(identity - half)) * (identity + half) * *f;
                });
        }
        let deformation = &self.deformation;
        let outputs = self.updated.par_iter_mut();
        for_each_particle(self.plastic.as_mut(), outputs, |i, updated, slot| {
            let f = deformation[i];
            let (density, stress) = respond(materials.at(i), &f, slot);
            // V_i σ_i = J V⁰ P Fᵀ / J, with the hourglass term −½ Σ_j c_ij r_ij ⊗ ΔX_ij Fᵀ.
            let (hourglass_conjugate, hourglass_energy) =
                hourglass.stress_term(pairs, i, x, reference, deformation);
            let conjugate =
                stress * f.transpose() * reference_volumes[i] - hourglass_conjugate * f.transpose();
            *updated = (
                f,
                conjugate,
                reference_volumes[i] * density + 0.5 * hourglass_energy,
            );
        });
        let updated = &self.updated;
        pressure_vectors(nb, &self.reverse, a, volumes, &mut self.unit_pressure_force);
        let reverse = &self.reverse;
        let (pressure, g) = (&self.uniform_pressure, &self.unit_pressure_force);
        let pressure = (pressure.pressure != 0.0).then_some(pressure);
        let artificial = self.options.artificial_stress.map(|coefficients| {
            let w_h = self.kernel.value(self.options.spacing);
            ArtificialStress::new(coefficients, updated, reference_volumes, w_h)
        });
        let stabilised = pressure.is_some() || artificial.is_some();
        self.stabilisation_force
            .par_iter_mut()
            .enumerate()
            .for_each(|(k, f)| {
                let mut total = Point::<D>::zeros();
                if let Some(pressure) = pressure {
                    pressure.add_force(k, &mut total, &updated[k].0, &g[k]);
                }
                if let Some(artificial) = &artificial {
                    artificial.add_force(k, &mut total, nb, kernels, updated, reference_volumes);
                }
                *f = total;
            });
        let stabilisation_force = &self.stabilisation_force;
        self.force
            .par_iter_mut()
            .enumerate()
            .for_each(|(k, force)| {
                let range = offsets[k]..offsets[k + 1];
                let sum_a: Point<D> = a[range.clone()].iter().sum();
                let mut total = updated[k].1 * sum_a;
                for (&j, &p) in nb.neighbours(k).iter().zip(&reverse[range]) {
                    total -= updated[j as usize].1 * a[p];
                }
                hourglass.add_force(pairs, k, &mut total, x, reference, deformation);
                if stabilised {
                    total += stabilisation_force[k];
                }
                *force = total;
            });
        self.energy
            .par_iter_mut()
            .zip(&self.updated)
            .for_each(|(e, (_, _, energy))| *e = *energy);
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
        let support = self.kernel.support();
        (0..self.neighbours.node_count())
            .flat_map(|i| {
                self.neighbours
                    .neighbours(i)
                    .iter()
                    .map(move |&j| (x[j as usize] - x[i]).norm())
            })
            .filter(|r| *r < support)
            .fold(f64::INFINITY, f64::min)
    }

    fn hourglass_frequency(&self) -> f64 {
        self.hourglass.frequency
    }

    fn geometry_mismatch(&self, x: &[Point<D>]) -> Option<f64> {
        Some(
            self.reference_stencils
                .volume_mismatch(x, &self.deformation),
        )
    }

    fn nonconservative_forces(&self) -> Option<&[Point<D>]> {
        (self.options.uniform_pressure != 0.0 || self.options.artificial_stress.is_some())
            .then_some(self.stabilisation_force.as_slice())
    }

    /// `(∇*1)_k = −g_k / V_k` of the current gradient, with the volumes `J_k V⁰_k` it was built
    /// with. There are no boundary terms in this formulation, so at a free surface it is the
    /// (non-zero) outward area vector over the volume; inside, it measures how far the current
    /// cloud is from compatibility.
    fn current_dual_one(&self) -> Option<Vec<Point<D>>> {
        Some(
            self.unit_pressure_force
                .iter()
                .zip(&self.previous_deformation)
                .zip(&self.reference_volumes)
                .map(|((g, f), v0)| -g / (determinant(f) * v0))
                .collect(),
        )
    }

    fn plastic_states(&self) -> Option<&[PlasticState]> {
        self.plastic.as_ref().map(PlasticHistory::current)
    }

    /// `F_i`, then the `F_i` before them (whose `J_i` gave the volumes of the last gradient),
    /// then the committed plastic states of a plastic body.
    fn state_variables(&self) -> Vec<f64> {
        let mut values: Vec<f64> = self
            .deformation
            .iter()
            .chain(&self.previous_deformation)
            .flat_map(|f| f.iter().copied())
            .collect();
        if let Some(plastic) = &self.plastic {
            values.extend(plastic.values());
        }
        values
    }

    /// Restores [`state_variables`](Formulation::state_variables); with `F_i` only (`D² N`
    /// values), the previous ones are taken equal to them.
    fn set_state_variables(&mut self, values: &[f64]) {
        let (values, plastic) = PlasticHistory::split_values(self.plastic.as_ref(), values);
        if let Some(history) = &mut self.plastic {
            history.set_values(plastic);
        }
        let mut chunks = values.chunks_exact(D * D);
        for f in self
            .deformation
            .iter_mut()
            .chain(&mut self.previous_deformation)
        {
            if let Some(chunk) = chunks.next() {
                *f = Tensor::<D>::from_column_slice(chunk);
            }
        }
        if values.len() < 2 * D * D * self.deformation.len() {
            self.previous_deformation.copy_from_slice(&self.deformation);
        }
    }
}
