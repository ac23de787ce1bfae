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
/// Chunks per rayon thread in one batch.
const CHUNKS_PER_THREAD: usize = 8;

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

/// Estimated mean stencil size (+10 %) from the rows of up to 64 evenly spaced nodes, used to
/// allocate index arrays once instead of growing them.
fn estimate_mean_row(n: usize, row: &impl Fn(usize, &mut Vec<u32>)) -> f64 {
    let samples = n.min(64);
    if samples == 0 {
        return 0.0;
    }
    let mut scratch = Vec::new();
    for s in 0..samples {
        row(s * n / samples, &mut scratch);
    }
    1.1 * scratch.len() as f64 / samples as f64
}

/// An empty index array with room for `rows` rows of `mean` entries, if the allocator grants it
/// (a wild estimate on a clustered cloud must not abort: the array then just grows).
fn with_room(rows: usize, mean: f64) -> Vec<u32> {
    let mut v = Vec::new();
    // `as` saturates; `try_reserve` reports instead of aborting.
    let _ = v.try_reserve((rows as f64 * mean) as usize);
    v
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
        let mut indices = with_room(n, estimate_mean_row(n, &row));
        gather_range(0..n, &mut offsets, &mut indices, &row);
        return Neighbours::from_parts_unchecked(offsets, indices);
    }
    // Batches of a few chunks per thread: each chunk yields its row ends (relative to the chunk)
    // and its indices, appended in node order; dropping a batch before the next one lets the
    // allocator reuse its memory (fewer page faults than keeping all chunks alive).
    let mean = estimate_mean_row(n, &row);
    let batch = CHUNK * CHUNKS_PER_THREAD * rayon::current_num_threads();
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0);
    let mut indices = with_room(n, mean);
    for first in (0..n).step_by(batch) {
        let last = (first + batch).min(n);
        let chunks: Vec<(Vec<usize>, Vec<u32>)> = (first..last)
            .into_par_iter()
            .step_by(CHUNK)
            .map(|start| {
                let range = start..(start + CHUNK).min(last);
                let mut ends = Vec::with_capacity(range.len());
                let mut chunk = with_room(range.len(), mean);
                gather_range(range, &mut ends, &mut chunk, &row);
                (ends, chunk)
            })
            .collect();
        for (ends, chunk) in chunks {
            let base = indices.len();
            offsets.extend(ends.iter().map(|e| base + e));
            indices.extend_from_slice(&chunk);
        }
    }
    Neighbours::from_parts_unchecked(offsets, indices)
}
