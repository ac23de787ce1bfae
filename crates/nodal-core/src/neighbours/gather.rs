//! The row driver: builds a [`Neighbours`] from a per-node gather, serially or with rayon.
//!
//! Each node `i` computes only its own row `N(i)` (the `row` callback pushes the members in any
//! order; the driver sorts them), so the parallel result equals the serial one bit for bit.

use rayon::prelude::*;

use super::Neighbours;

/// Nodes per rayon task: large enough to amortise the per-chunk buffers, small enough to
/// balance two to a few dozen threads. Tiny under `cfg(test)` so that small test clouds
/// exercise the chunked path.
const CHUNK: usize = if cfg!(test) { 7 } else { 2048 };

/// Gathers rows `0..n` in node order into one CSR pair list.
fn gather_range(
    range: std::ops::Range<usize>,
    offsets: &mut Vec<usize>,
    indices: &mut Vec<u32>,
    row: &(impl Fn(usize, &mut Vec<u32>) + Sync),
) {
    for i in range {
        let start = indices.len();
        row(i, indices);
        indices[start..].sort_unstable();
        offsets.push(indices.len());
    }
}

/// Builds the CSR pair list of `n` nodes from `row(i, out)`, which appends the members of
/// `N(i)` to `out` in any order. `parallel` runs chunks of nodes on the rayon pool and
/// concatenates them in node order, so the output does not depend on it.
pub(crate) fn build_rows(
    n: usize,
    parallel: bool,
    row: impl Fn(usize, &mut Vec<u32>) + Sync,
) -> Neighbours {
    if !parallel || n <= CHUNK {
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        let mut indices = Vec::new();
        gather_range(0..n, &mut offsets, &mut indices, &row);
        return Neighbours::from_parts_unchecked(offsets, indices);
    }
    // Each chunk yields its row ends (relative to the chunk) and its indices.
    let chunks: Vec<(Vec<usize>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let range = c * CHUNK..((c + 1) * CHUNK).min(n);
            let mut ends = Vec::with_capacity(range.len());
            let mut indices = Vec::new();
            gather_range(range, &mut ends, &mut indices, &row);
            (ends, indices)
        })
        .collect();
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0);
    for (ends, _) in &chunks {
        let base = *offsets.last().unwrap_or(&0);
        offsets.extend(ends.iter().map(|e| base + e));
    }
    let total = *offsets.last().unwrap_or(&0);
    let mut indices = vec![0_u32; total];
    // Copy every chunk into its own disjoint slice of the output, in parallel.
    let mut slices = Vec::with_capacity(chunks.len());
    let mut rest = indices.as_mut_slice();
    for (_, chunk) in &chunks {
        let (head, tail) = rest.split_at_mut(chunk.len());
        slices.push(head);
        rest = tail;
    }
    slices
        .into_par_iter()
        .zip(chunks.par_iter())
        .for_each(|(dst, (_, src))| dst.copy_from_slice(src));
    Neighbours::from_parts_unchecked(offsets, indices)
}
