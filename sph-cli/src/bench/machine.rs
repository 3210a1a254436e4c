//! The machine's sustainable memory bandwidth, measured by the bench
//! itself: McCalpin's STREAM copy (`a = b`) and triad (`a = b + s c`)
//! over arrays far larger than the caches, on one thread and on the
//! bench's rayon threads. It is the bandwidth-bound limit that the
//! stages' times are read against (issue 18).
//!
//! As STREAM does, each kernel's best of [`REPEATS`] runs is kept and its
//! bytes are those it names: 16 per element for copy, 24 for triad (the
//! write-allocate traffic of the stored array is not counted).
//!
//! Beside it, the arithmetic peak of the instructions this build emits
//! ([`peak_flops`]): independent multiply-add chains held in registers,
//! in f32 and f64, the compute-bound limit.

use rayon::prelude::*;
use std::time::Instant;

/// Runs of each kernel; the fastest is kept.
pub const REPEATS: usize = 5;

/// One measurement of the memory bandwidth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bandwidth {
    /// Threads the kernels ran on.
    pub threads: usize,
    /// Each array's size (MiB of f64).
    pub mib: usize,
    /// STREAM copy (GB/s, 1e9 bytes).
    pub copy_gbs: f64,
    /// STREAM triad (GB/s).
    pub triad_gbs: f64,
}

/// A pool of `threads` threads for `what`'s kernels.
fn pool(threads: usize, what: &str) -> Result<rayon::ThreadPool, String> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("{what}: cannot start {threads} threads: {e}"))
}

/// The shortest of [`REPEATS`] runs of `f` (s), at least 1 ns.
fn best_of(mut f: impl FnMut()) -> f64 {
    (0..REPEATS)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
        .max(1e-9)
}

/// Measures copy and triad on `threads` threads with arrays of `mib` MiB
/// each (three arrays). Errors name what could not be had.
pub fn measure(threads: usize, mib: usize) -> Result<Bandwidth, String> {
    if threads == 0 || mib == 0 {
        return Err(format!(
            "bandwidth: threads and MiB must be >= 1 (got {threads}, {mib})"
        ));
    }
    let pool = pool(threads, "bandwidth")?;
    let n = mib * (1 << 20) / size_of::<f64>();
    // Blocks of 64 Ki elements, each thread's first touch placing them.
    const BLOCK: usize = 1 << 16;
    pool.install(|| {
        let init = |v: f64| -> Vec<f64> {
            let mut a = Vec::with_capacity(n);
            a.par_extend((0..n).into_par_iter().with_min_len(BLOCK).map(|_| v));
            a
        };
        let (mut a, b, c) = (init(0.0), init(1.0), init(2.0));
        let s = 3.0;
        let copy = best_of(|| {
            a.par_chunks_mut(BLOCK)
                .zip(b.par_chunks(BLOCK))
                .for_each(|(a, b)| a.copy_from_slice(b));
        });
        let triad = best_of(|| {
            a.par_chunks_mut(BLOCK)
                .zip(b.par_chunks(BLOCK).zip(c.par_chunks(BLOCK)))
                .for_each(|(a, (b, c))| {
                    for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
                        *a = b + s * c;
                    }
                });
        });
        // The triad's result, read so that it is computed: 1 + 3 * 2.
        if a.first().is_some_and(|&v| v != 7.0) {
            return Err("bandwidth: the triad computed a wrong value".to_owned());
        }
        let bytes = n as f64 * size_of::<f64>() as f64;
        Ok(Bandwidth {
            threads,
            mib,
            copy_gbs: 2.0 * bytes / copy / 1e9,
            triad_gbs: 3.0 * bytes / triad / 1e9,
        })
    })
}

/// The arithmetic rate of this build's code on one machine (GFLOP/s, a
/// multiply and an add counted as two).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flops {
    /// Threads the kernels ran on.
    pub threads: usize,
    /// f32 and f64 rates (GFLOP/s).
    pub f32_gflops: f64,
    pub f64_gflops: f64,
}

/// Independent accumulators per thread: enough chains to hide the adds'
/// latency in vector registers.
const LANES: usize = 32;

/// Rounds of `x <- x * a + b` over the accumulators per timed run.
const ROUNDS: usize = 1 << 22;

/// `ROUNDS` multiply-add rounds on `LANES` accumulators; returns their sum
/// (which the caller keeps, so nothing is optimised away).
fn chains<T>(a: T, b: T) -> T
where
    T: Copy + Default + std::ops::Mul<Output = T> + std::ops::Add<Output = T>,
{
    // Opaque starts: the compiler may not merge the equal lanes, nor
    // spill them every round.
    let mut acc = std::hint::black_box([T::default(); LANES]);
    let (a, b) = std::hint::black_box((a, b));
    for _ in 0..ROUNDS {
        for x in &mut acc {
            *x = *x * a + b;
        }
    }
    acc.iter().fold(T::default(), |s, &x| s + x)
}

/// Measures the multiply-add rate on `threads` threads: each runs
/// [`chains`] at once, best of [`REPEATS`].
pub fn peak_flops(threads: usize) -> Result<Flops, String> {
    if threads == 0 {
        return Err("peak flops: threads must be >= 1".to_owned());
    }
    let pool = pool(threads, "peak flops")?;
    let rate = |run: &(dyn Fn() -> f64 + Sync)| {
        let best = best_of(|| {
            let sum: f64 = pool.install(|| (0..threads).into_par_iter().map(|_| run()).sum());
            std::hint::black_box(sum);
        });
        (threads * ROUNDS * LANES * 2) as f64 / best / 1e9
    };
    // 0.5 x + 0.25 stays finite: the accumulators approach 0.5.
    Ok(Flops {
        threads,
        f32_gflops: rate(&|| f64::from(chains(0.5f32, 0.25f32))),
        f64_gflops: rate(&|| chains(0.5f64, 0.25f64)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_arithmetic_peak_is_finite_and_the_chains_compute() {
        // The chains converge to b / (1 - a) = 0.5 each.
        assert!((chains(0.5f64, 0.25) - 0.5 * LANES as f64).abs() < 1e-9);
        let f = peak_flops(1).unwrap_or_else(|e| panic!("{e}"));
        assert!(f.f32_gflops.is_finite() && f.f32_gflops > 0.0, "{f:?}");
        assert!(f.f64_gflops.is_finite() && f.f64_gflops > 0.0, "{f:?}");
        assert!(peak_flops(0).is_err());
    }

    #[test]
    fn the_kernels_run_and_report_a_finite_bandwidth() {
        // Contract: both kernels run (the triad's value is checked inside),
        // the rates are positive and finite, and bad sizes are errors.
        let b = measure(2, 8).unwrap_or_else(|e| panic!("{e}"));
        assert!(b.copy_gbs.is_finite() && b.copy_gbs > 0.0, "{b:?}");
        assert!(b.triad_gbs.is_finite() && b.triad_gbs > 0.0, "{b:?}");
        assert!(measure(0, 8).is_err());
        assert!(measure(1, 0).unwrap_err().contains("MiB"));
    }
}
