//! The memory bandwidth of this machine, the bound of the memory-bound step loops
//! (`docs/performance.md`, cost model).
//!
//! Group `bandwidth`: over arrays of 2²⁵ `f64` (256 MiB each, far beyond the caches), on 1 and
//! 2 threads, in bytes moved per second:
//! - `copy`: `b_i = a_i`, STREAM's copy, counted as 16 B per element (one read, one write; the
//!   write-allocate read is not counted, as in STREAM);
//! - `read`: `Σ a_i`, 8 B per element, what a pass over the pair arrays does.
//!
//! Run with `cargo bench --bench bandwidth`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rayon::prelude::*;

/// Elements per array.
const LENGTH: usize = 1 << 25;

/// Elements per parallel task, so that each thread streams long contiguous runs.
const CHUNK: usize = 1 << 16;

/// `Σ a_i` with eight independent partial sums, so that the loop is bound by the loads and
/// not by the latency of one chain of additions.
fn read(a: &[f64]) -> f64 {
    let mut sums = [0.0; 8];
    for block in a.chunks_exact(8) {
        for (s, x) in sums.iter_mut().zip(block) {
            *s += x;
        }
    }
    sums.iter().sum()
}

fn bench_bandwidth(c: &mut Criterion) {
    let source: Vec<f64> = (0..LENGTH).map(|i| i as f64).collect();
    let mut target = vec![0.0; LENGTH];
    let mut group = c.benchmark_group("bandwidth");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(6));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.throughput(Throughput::Bytes(16 * LENGTH as u64));
        group.bench_function(
            BenchmarkId::new("copy", format!("{threads}_threads")),
            |b| {
                b.iter(|| {
                    pool.install(|| {
                        target
                            .par_chunks_mut(CHUNK)
                            .zip(source.par_chunks(CHUNK))
                            .for_each(|(t, s)| t.copy_from_slice(s))
                    })
                })
            },
        );
        group.throughput(Throughput::Bytes(8 * LENGTH as u64));
        group.bench_function(
            BenchmarkId::new("read", format!("{threads}_threads")),
            |b| b.iter(|| pool.install(|| source.par_chunks(CHUNK).map(read).sum::<f64>())),
        );
    }
    group.finish();
}

criterion_group!(benches, bench_bandwidth);
criterion_main!(benches);
