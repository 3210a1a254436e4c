//! The machine's sustainable memory bandwidth, measured by the bench
//! itself: McCalpin's STREAM copy (`a = b`) and triad (`a = b + s c`)
//! over arrays far larger than the caches, on one thread and on the
//! bench's rayon threads. It is the bandwidth-bound limit that the
//! stages' times are read against (issue 18).
//!
//! As STREAM does, each kernel's best of [`REPEATS`] runs is kept and its
//! bytes are those it names: 16 per element for copy, 24 for triad (the
//! write-allocate traffic of the stored array is not counted).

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

/// Measures copy and triad on `threads` threads with arrays of `mib` MiB
/// each (three arrays). Errors name what could not be had.
pub fn measure(threads: usize, mib: usize) -> Result<Bandwidth, String> {
    if threads == 0 || mib == 0 {
        return Err(format!(
            "bandwidth: threads and MiB must be >= 1 (got {threads}, {mib})"
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("bandwidth: cannot start {threads} threads: {e}"))?;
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
        let best = |f: &mut dyn FnMut()| {
            (0..REPEATS)
                .map(|_| {
                    let t0 = Instant::now();
                    f();
                    t0.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min)
                .max(1e-9)
        };
        let copy = best(&mut || {
            a.par_chunks_mut(BLOCK)
                .zip(b.par_chunks(BLOCK))
                .for_each(|(a, b)| a.copy_from_slice(b));
        });
        let triad = best(&mut || {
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

#[cfg(test)]
mod tests {
    use super::*;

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
