//! [`Neighbours`]: the stencils of all nodes as a symmetric CSR pair list.

use super::NeighbourError;

/// Stencils of all nodes as a symmetric CSR pair list.
///
/// For node `i`, [`neighbours(i)`](Self::neighbours) is the ascending list of the `j ≠ i` with
/// `|x_j − x_i|² < H²` (the self pair is excluded), stored as
/// `indices[offsets[i]..offsets[i + 1]]`. The list is symmetric: `j ∈ N(i) ⇔ i ∈ N(j)`, so the
/// number of directed pairs `Σ_i |N(i)|` is even.
///
/// Indices are `u32`, which halves the bytes moved in pair loops and limits a cloud to
/// `u32::MAX` nodes. The [`Default`] value is the stencil set of an empty cloud, with empty
/// `offsets`; every search returns exactly this value for zero points.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Neighbours {
    offsets: Vec<usize>,
    indices: Vec<u32>,
}

impl Neighbours {
    /// Wraps a CSR pair list after checking every invariant.
    ///
    /// `offsets` must be empty (no nodes, with `indices` empty) or hold `n + 1` entries starting
    /// at 0, non-decreasing and ending at `indices.len()`; each row must be strictly ascending,
    /// with entries `< n` and without its own index; and the relation must be symmetric.
    ///
    /// # Errors
    /// [`NeighbourError::InvalidCsr`] naming the first broken invariant, or
    /// [`NeighbourError::TooManyNodes`] if `n > u32::MAX`.
    pub fn from_csr(offsets: Vec<usize>, indices: Vec<u32>) -> Result<Self, NeighbourError> {
        let invalid = |msg: String| Err(NeighbourError::InvalidCsr(msg));
        if offsets.is_empty() {
            if !indices.is_empty() {
                return invalid(format!(
                    "empty offsets with {} indices (need n + 1 offsets)",
                    indices.len()
                ));
            }
            return Ok(Self::default());
        }
        let n = offsets.len() - 1;
        if u32::try_from(n).is_err() {
            return Err(NeighbourError::TooManyNodes(n));
        }
        if offsets[0] != 0 {
            return invalid(format!("offsets[0] = {} (must be 0)", offsets[0]));
        }
        if offsets[n] != indices.len() {
            return invalid(format!(
                "offsets[{n}] = {} but there are {} indices",
                offsets[n],
                indices.len()
            ));
        }
        if let Some(i) = offsets.windows(2).position(|w| w[1] < w[0]) {
            return invalid(format!(
                "offsets decrease at node {i}: {} > {}",
                offsets[i],
                offsets[i + 1]
            ));
        }
        let candidate = Self { offsets, indices };
        for i in 0..n {
            let row = candidate.neighbours(i);
            if let Some(&j) = row.iter().find(|&&j| j as usize >= n) {
                return invalid(format!("node {i} lists {j}, but there are {n} nodes"));
            }
            if row.contains(&(i as u32)) {
                return invalid(format!("node {i} lists itself"));
            }
            if let Some(w) = row.windows(2).find(|w| w[1] <= w[0]) {
                return invalid(format!(
                    "row {i} is not strictly ascending: {} then {}",
                    w[0], w[1]
                ));
            }
        }
        if let Some((i, j)) = candidate.first_asymmetric_pair() {
            return invalid(format!("node {i} lists {j} but {j} does not list {i}"));
        }
        Ok(candidate)
    }

    /// Wraps CSR arrays produced by a search, which are valid by construction.
    pub(crate) fn from_parts_unchecked(offsets: Vec<usize>, indices: Vec<u32>) -> Self {
        debug_assert!(offsets.last() == Some(&indices.len()));
        if offsets.len() == 1 {
            return Self::default();
        }
        Self { offsets, indices }
    }

    /// Number of nodes `n`.
    pub fn node_count(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Number of directed pairs `Σ_i |N(i)|` (each unordered pair counts twice).
    pub fn pair_count(&self) -> usize {
        self.indices.len()
    }

    /// The ascending stencil `N(i)`.
    ///
    /// An `i ≥ n` yields the empty slice, so this never panics.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        match (self.offsets.get(i), self.offsets.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.indices[a..b],
            _ => &[],
        }
    }

    /// Row starts: `N(i) = indices[offsets[i]..offsets[i + 1]]`; `n + 1` entries, or none
    /// for the empty cloud.
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }

    /// `data`, one entry per directed pair in CSR order, cut into the rows of the nodes (row
    /// `i` holds the entries of the pairs `(i, j)`, `j ∈ N(i)`), for one task per row.
    ///
    /// # Panics
    /// If `data` does not hold [`pair_count`](Self::pair_count) entries.
    pub fn rows_mut<'a, T>(&self, data: &'a mut [T]) -> Vec<&'a mut [T]> {
        assert_eq!(data.len(), self.pair_count(), "one entry per pair");
        let mut rows = Vec::with_capacity(self.node_count());
        let mut rest = data;
        for w in self.offsets.windows(2) {
            let (row, tail) = rest.split_at_mut(w[1] - w[0]);
            rows.push(row);
            rest = tail;
        }
        rows
    }

    /// All stencils concatenated in node order.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Stencil sizes `|N(i)|` for every node.
    pub fn counts(&self) -> Vec<usize> {
        self.offsets.windows(2).map(|w| w[1] - w[0]).collect()
    }

    /// Whether `j ∈ N(i) ⇔ i ∈ N(j)` for all pairs (always true for values built by this
    /// module; kept as a cheap check for tests and debugging). Cost `O(P log k)` for `P` pairs
    /// and stencils of size `k`.
    pub fn is_symmetric(&self) -> bool {
        self.first_asymmetric_pair().is_none()
    }

    /// The first `(i, j)` with `j ∈ N(i)` but `i ∉ N(j)`, found by binary search in the
    /// sorted rows.
    fn first_asymmetric_pair(&self) -> Option<(usize, u32)> {
        (0..self.node_count()).find_map(|i| {
            self.neighbours(i)
                .iter()
                .find(|&&j| {
                    self.neighbours(j as usize)
                        .binary_search(&(i as u32))
                        .is_err()
                })
                .map(|&j| (i, j))
        })
    }
}
