//! [`Body`]: the reference configuration of a total-Lagrangian body, with one record per directed
//! pair laid out for the force loop.

use nodal_core::discretise::Discretisation;
use nodal_core::neighbours::Neighbours;
use nodal_core::operator::Gradient;
use nodal_core::Point;

use crate::materials::Materials;

/// What the force loop reads for the directed pair `(i, j)`, `j ∈ N(i)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair<const D: usize> {
    /// The neighbour `j`.
    pub j: u32,
    /// `a_ij`, the gradient coefficient of the pair in the reference configuration.
    pub a: Point<D>,
    /// `a_ji`, the coefficient of the reverse pair.
    pub a_reverse: Point<D>,
    /// `ΔX_ij = X_j − X_i`.
    pub offset: Point<D>,
    /// Hourglass weight `w_ij = V_i ŵ_ij / |ΔX_ij|²`, `ŵ_ij = V_j W_ij / Σ_k V_k W_ik`.
    pub weight: f64,
    /// `w_ji`.
    pub weight_reverse: f64,
}

/// The reference configuration: positions `X_i`, volumes `V_i`, masses `m_i = ρ₀_i V_i`, and the
/// gradient `∇_i u = Σ_j a_ij (u_j − u_i)` as [`Pair`] records in CSR order.
#[derive(Clone, Debug, PartialEq)]
pub struct Body<const D: usize> {
    /// `X_i`.
    pub reference: Vec<Point<D>>,
    /// `V_i`.
    pub volumes: Vec<f64>,
    /// `m_i`.
    pub masses: Vec<f64>,
    /// Row `i` is `pairs[offsets[i]..offsets[i + 1]]`.
    pub offsets: Vec<usize>,
    /// The directed pairs.
    pub pairs: Vec<Pair<D>>,
    /// `Σ_j a_ij` per node.
    pub gradient_sums: Vec<Point<D>>,
}

impl<const D: usize> Body<D> {
    /// Builds the body from a cloud's operators in the reference configuration: `neighbours`
    /// (symmetric), `reverse` (index of `(j, i)` for each pair `(i, j)`), `gradient`, pair kernel
    /// values `W_ij` (CSR order), volumes `V_i` and masses `m_i`.
    ///
    /// # Panics
    /// If the lengths disagree.
    pub fn new(
        reference: Vec<Point<D>>,
        neighbours: &Neighbours,
        reverse: &[usize],
        gradient: &Gradient<D>,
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
        let offsets = neighbours.offsets().to_vec();
        let indices = neighbours.indices();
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
        let pairs = (0..p)
            .map(|k| {
                let i = neighbours_row(&offsets, k);
                let j = indices[k];
                Pair {
                    j,
                    a: gradient.coefficients[k],
                    a_reverse: gradient.coefficients[reverse[k]],
                    offset: reference[j as usize] - reference[i],
                    weight: weights[k],
                    weight_reverse: weights[reverse[k]],
                }
            })
            .collect();
        let gradient_sums = (0..n)
            .map(|i| {
                gradient.coefficients[offsets[i]..offsets[i + 1]]
                    .iter()
                    .sum()
            })
            .collect();
        Self {
            reference,
            volumes,
            masses,
            offsets,
            pairs,
            gradient_sums,
        }
    }

    /// The body of a cloud's operators in the reference configuration `points`, its particles
    /// of `materials` (masses `m_i = ρ₀_i V_i`).
    pub fn from_discretisation(
        points: Vec<Point<D>>,
        discretisation: &Discretisation<D>,
        materials: &Materials,
    ) -> Self {
        Self::new(
            points,
            &discretisation.neighbours,
            &discretisation.reverse,
            &discretisation.gradient,
            &discretisation.kernels.value,
            discretisation.volumes.clone(),
            materials.masses(&discretisation.volumes),
        )
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.reference.len()
    }

    /// Whether the body has no node.
    pub fn is_empty(&self) -> bool {
        self.reference.is_empty()
    }

    /// The pairs of row `i`.
    pub fn row(&self, i: usize) -> &[Pair<D>] {
        &self.pairs[self.offsets[i]..self.offsets[i + 1]]
    }

    /// The smallest reference pair distance.
    pub fn min_pair_distance(&self) -> f64 {
        self.pairs
            .iter()
            .map(|p| p.offset.norm())
            .fold(f64::INFINITY, f64::min)
    }

    /// The smallest distance between the particles of a pair at positions `x`.
    pub fn min_pair_distance_at(&self, x: &[Point<D>]) -> f64 {
        (0..self.len())
            .flat_map(|i| {
                self.row(i)
                    .iter()
                    .map(move |p| (x[p.j as usize] - x[i]).norm())
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// The row that holds pair `k` (offsets are sorted).
fn neighbours_row(offsets: &[usize], k: usize) -> usize {
    offsets.partition_point(|&o| o <= k) - 1
}
