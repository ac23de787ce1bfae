//! [`Body`]: the reference configuration of a total-Lagrangian body, its pair arrays laid out
//! for the force loop.

use nodal_core::discretise::Discretisation;
use nodal_core::neighbours::Neighbours;
use nodal_core::operator::Gradient;
use nodal_core::Point;

use crate::materials::Materials;

/// The reference configuration: positions `X_i`, volumes `V_i`, masses `m_i = ρ₀_i V_i`, and the
/// gradient `∇_i u = Σ_j a_ij (u_j − u_i)` on the stencils `N(i)`, with one entry per directed
/// pair `(i, j)`, `j ∈ N(i)`, in CSR order in each of the pair arrays. The pair arrays are
/// separate (a structure of arrays) so that each pass of the force loop streams only what it
/// reads; `ΔX_ij = X_j − X_i` is not stored, the loops recompute it from the positions.
#[derive(Clone, Debug, PartialEq)]
pub struct Body<const D: usize> {
    /// `X_i`.
    pub reference: Vec<Point<D>>,
    /// `V_i`.
    pub volumes: Vec<f64>,
    /// `m_i`.
    pub masses: Vec<f64>,
    /// The stencils: row `i` holds the pairs `offsets[i]..offsets[i + 1]`.
    pub neighbours: Neighbours,
    /// `a_ij`, the gradient coefficient of each pair in the reference configuration.
    pub gradient: Vec<Point<D>>,
    /// `a_ji`, the coefficient of the reverse pair.
    pub gradient_reverse: Vec<Point<D>>,
    /// Hourglass weight `w_ij = V_i ŵ_ij / |ΔX_ij|²`, `ŵ_ij = V_j W_ij / Σ_k V_k W_ik`.
    pub weights: Vec<f64>,
    /// `w_ji`.
    pub weights_reverse: Vec<f64>,
    /// `Σ_j a_ij` per node.
    pub gradient_sums: Vec<Point<D>>,
}

impl<const D: usize> Body<D> {
    /// Builds the body from a cloud's operators in the reference configuration, taking
    /// `neighbours` (symmetric) and `gradient` over: `reverse` (index of `(j, i)` for each pair
    /// `(i, j)`), pair kernel values `W_ij` (CSR order), volumes `V_i` and masses `m_i`.
    ///
    /// # Panics
    /// If the lengths disagree.
    pub fn new(
        reference: Vec<Point<D>>,
        neighbours: Neighbours,
        reverse: &[usize],
        gradient: Gradient<D>,
        kernel_values: &[f64],
        volumes: Vec<f64>,
        masses: Vec<f64>,
    ) -> Self {
        let n = neighbours.node_count();
        let p = neighbours.pair_count();
        assert_eq!(reference.len(), n, "positions");
        assert_eq!(volumes.len(), n, "volumes");
        assert_eq!(masses.len(), n, "masses");
        assert_eq!(reverse.len(), p, "reverse pairs");
        assert_eq!(gradient.coefficients.len(), p, "gradient coefficients");
        assert_eq!(kernel_values.len(), p, "kernel values");
        let (offsets, indices) = (neighbours.offsets(), neighbours.indices());
        let mut weights = vec![0.0; p];
        for i in 0..n {
            let row = offsets[i]..offsets[i + 1];
            let total: f64 = row
                .clone()
                .map(|k| volumes[indices[k] as usize] * kernel_values[k])
                .sum();
            for k in row {
                let j = indices[k] as usize;
                let distance_squared = (reference[j] - reference[i]).norm_squared();
                weights[k] = volumes[i] * volumes[j] * kernel_values[k] / total / distance_squared;
            }
        }
        let coefficients = gradient.coefficients;
        let gradient_reverse = reverse.iter().map(|&k| coefficients[k]).collect();
        let weights_reverse = reverse.iter().map(|&k| weights[k]).collect();
        let gradient_sums = (0..n)
            .map(|i| coefficients[offsets[i]..offsets[i + 1]].iter().sum())
            .collect();
        Self {
            reference,
            volumes,
            masses,
            neighbours,
            gradient: coefficients,
            gradient_reverse,
            weights,
            weights_reverse,
            gradient_sums,
        }
    }

    /// The body of a cloud's operators in the reference configuration `points`, its particles
    /// of `materials` (masses `m_i = ρ₀_i V_i`): the stencils and the gradient are taken over,
    /// the rest of `discretisation` is dropped once the pairs are built.
    pub fn from_discretisation(
        points: Vec<Point<D>>,
        discretisation: Discretisation<D>,
        materials: &Materials,
    ) -> Self {
        let masses = materials.masses(&discretisation.volumes);
        let Discretisation {
            neighbours,
            kernel_values,
            volumes,
            gradient,
            reverse,
            ..
        } = discretisation;
        Self::new(
            points,
            neighbours,
            &reverse,
            gradient,
            &kernel_values,
            volumes,
            masses,
        )
    }

    /// The hourglass stiffness `c_ij = G_i w_ij + G_j w_ji` of every pair (CSR order), for the
    /// moduli `G_i`: what each pair carries once in the energy `¼ Σ_i Σ_j c_ij |r_ij|²` of the
    /// control ([`Forces`](crate::Forces)).
    pub fn hourglass_stiffness(&self, moduli: &[f64]) -> Vec<f64> {
        (0..self.len())
            .flat_map(|i| {
                self.pairs(i).map(move |(k, j)| {
                    moduli[i] * self.weights[k] + moduli[j] * self.weights_reverse[k]
                })
            })
            .collect()
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.reference.len()
    }

    /// Whether the body has no node.
    pub fn is_empty(&self) -> bool {
        self.reference.is_empty()
    }

    /// The pair indices of row `i`.
    pub fn row(&self, i: usize) -> std::ops::Range<usize> {
        let offsets = self.neighbours.offsets();
        offsets[i]..offsets[i + 1]
    }

    /// The neighbours `j ∈ N(i)` of row `i` with their pair indices `k`.
    pub fn pairs(&self, i: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.row(i)
            .zip(self.neighbours.neighbours(i))
            .map(|(k, &j)| (k, j as usize))
    }

    /// The smallest reference pair distance.
    pub fn min_pair_distance(&self) -> f64 {
        self.min_pair_distance_at(&self.reference)
    }

    /// The smallest distance between the particles of a pair at positions `x`.
    pub fn min_pair_distance_at(&self, x: &[Point<D>]) -> f64 {
        (0..self.len())
            .flat_map(|i| self.pairs(i).map(move |(_, j)| (x[j] - x[i]).norm()))
            .fold(f64::INFINITY, f64::min)
    }
}
