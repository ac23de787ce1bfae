//! [`Pattern`]: the symbolic 2-ring sparsity of nodal-integration stiffness matrices.

use nodal_core::neighbours::Neighbours;
use rayon::prelude::*;

/// The node-level sparsity of `K = Σ_i (…) G_iᵀ G_i`: row `k` holds every `l` such that `k` and
/// `l` both lie in `{i} ∪ N(i)` for some integration node `i`. Stencils are symmetric, so `i`
/// ranges over `{k} ∪ N(k)` and row `k = ⋃_{i ∈ {k} ∪ N(k)} ({i} ∪ N(i))`, the 2-ring of `k`.
/// Rows are sorted and include the diagonal; the pattern is symmetric.
///
/// Built row by row on rayon (each row by one task), so it does not depend on the thread count.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pattern {
    offsets: Vec<usize>,
    columns: Vec<u32>,
}

impl Pattern {
    /// The 2-ring pattern of `neighbours`.
    pub fn two_ring(neighbours: &Neighbours) -> Self {
        let n = neighbours.node_count();
        // Each task marks the nodes it has taken in a per-thread array (`seen[l] == k + 1`), so
        // only the distinct columns are sorted, not the `(1 + |N|)²` candidates.
        let rows: Vec<Vec<u32>> = (0..n)
            .into_par_iter()
            .map_init(
                || vec![0_u32; n],
                |seen, k| {
                    let stamp = k as u32 + 1;
                    let mut row = Vec::new();
                    let ring =
                        std::iter::once(k as u32).chain(neighbours.neighbours(k).iter().copied());
                    for i in ring {
                        let stencil = std::iter::once(i)
                            .chain(neighbours.neighbours(i as usize).iter().copied());
                        for l in stencil {
                            let mark = &mut seen[l as usize];
                            if *mark != stamp {
                                *mark = stamp;
                                row.push(l);
                            }
                        }
                    }
                    row.sort_unstable();
                    row
                },
            )
            .collect();
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        for row in &rows {
            offsets.push(offsets.last().copied().unwrap_or(0) + row.len());
        }
        let columns = rows.concat();
        Self { offsets, columns }
    }

    /// Number of rows (nodes).
    pub fn node_count(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// The sorted columns of row `k`.
    pub fn row(&self, k: usize) -> &[u32] {
        &self.columns[self.offsets[k]..self.offsets[k + 1]]
    }

    /// Row starts, `node_count + 1` entries.
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }

    /// Number of stored node pairs.
    pub fn nonzeros(&self) -> usize {
        self.columns.len()
    }
}
