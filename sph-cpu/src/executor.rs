//! How a loop over particles is driven: serially or on a rayon pool.
//!
//! The physics is written once, as closures over chunks of particles. An
//! executor only decides who runs which chunk. Chunks have a fixed size that
//! does not depend on the thread count, every chunk writes only its own
//! slots, and per-chunk results come back in chunk order, so serial and rayon
//! runs are bitwise identical for any number of threads.

use rayon::prelude::*;
use std::fmt::Debug;
use std::ops::Range;
use std::sync::Arc;

/// Particles per chunk: large enough to amortise scheduling, small enough to
/// balance 2 to 64 threads on 1e4 particles.
pub const CHUNK: usize = 512;

/// A loop driver. Implemented by [`Serial`] and [`Rayon`].
pub trait Executor: Clone + Send + Sync + Debug + 'static {
    /// `"serial"` or `"rayon"`.
    fn name(&self) -> &'static str;

    /// Threads the executor runs on.
    fn threads(&self) -> usize;

    /// Calls `f(first_index, chunk)` for consecutive chunks of `out` of
    /// length [`CHUNK`] (the last may be shorter).
    fn for_chunks<A, F>(&self, out: &mut [A], f: F)
    where
        A: Send,
        F: Fn(usize, &mut [A]) + Sync + Send;

    /// As [`for_chunks`](Self::for_chunks) over two arrays of equal length,
    /// collecting one result per chunk, in chunk order.
    fn for_chunks2<A, B, R, F>(&self, a: &mut [A], b: &mut [B], f: F) -> Vec<R>
    where
        A: Send,
        B: Send,
        R: Send,
        F: Fn(usize, &mut [A], &mut [B]) -> R + Sync + Send;

    /// `f(range)` for each chunk of `0..n`, results in chunk order.
    fn map_chunks<R, F>(&self, n: usize, f: F) -> Vec<R>
    where
        R: Send,
        F: Fn(Range<usize>) -> R + Sync + Send;

    /// `f(k, &mut items[k])` for every item (one item per task: items are
    /// whole chunks of work, such as a chunk's neighbour lists).
    fn for_each<A, F>(&self, items: &mut [A], f: F)
    where
        A: Send,
        F: Fn(usize, &mut A) + Sync + Send;

    /// Runs `f`, whose loops are this executor's, where they start
    /// cheapest: for rayon on one of the pool's own threads, so that each
    /// loop inside is pushed onto that thread's queue for the others to
    /// take instead of being handed over from outside the pool and waited
    /// for (see [`Rayon`]). Which thread runs which chunk never changes a
    /// result.
    fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        f()
    }
}

/// The particles of chunk `c` of `0..n`: the chunks every executor loop
/// and the neighbour lists share.
pub(crate) fn chunk_range(c: usize, n: usize) -> Range<usize> {
    c * CHUNK..((c + 1) * CHUNK).min(n)
}

/// Runs every chunk in order on the calling thread.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Serial;

impl Executor for Serial {
    fn name(&self) -> &'static str {
        "serial"
    }

    fn threads(&self) -> usize {
        1
    }

    fn for_chunks<A, F>(&self, out: &mut [A], f: F)
    where
        A: Send,
        F: Fn(usize, &mut [A]) + Sync + Send,
    {
        for (c, s) in out.chunks_mut(CHUNK).enumerate() {
            f(c * CHUNK, s);
        }
    }

    fn for_chunks2<A, B, R, F>(&self, a: &mut [A], b: &mut [B], f: F) -> Vec<R>
    where
        A: Send,
        B: Send,
        R: Send,
        F: Fn(usize, &mut [A], &mut [B]) -> R + Sync + Send,
    {
        a.chunks_mut(CHUNK)
            .zip(b.chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, (sa, sb))| f(c * CHUNK, sa, sb))
            .collect()
    }

    fn map_chunks<R, F>(&self, n: usize, f: F) -> Vec<R>
    where
        R: Send,
        F: Fn(Range<usize>) -> R + Sync + Send,
    {
        (0..n.div_ceil(CHUNK))
            .map(|c| f(chunk_range(c, n)))
            .collect()
    }

    fn for_each<A, F>(&self, items: &mut [A], f: F)
    where
        A: Send,
        F: Fn(usize, &mut A) + Sync + Send,
    {
        for (k, a) in items.iter_mut().enumerate() {
            f(k, a);
        }
    }
}

/// Runs chunks on a rayon thread pool: the global one, or one of its own
/// with a chosen thread count.
#[derive(Clone, Debug, Default)]
pub struct Rayon {
    pool: Option<Arc<rayon::ThreadPool>>,
}

impl Rayon {
    /// On rayon's global pool (one thread per core unless
    /// `RAYON_NUM_THREADS` says otherwise).
    #[must_use]
    pub fn global() -> Self {
        Self { pool: None }
    }

    /// On a pool of its own with `threads >= 1` threads.
    pub fn with_threads(threads: usize) -> Result<Self, sph_core::SolverError> {
        if threads == 0 {
            return Err(sph_core::ParameterError::plain("threads", "must be >= 1").into());
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("sph-rayon-{i}"))
            .build()
            .map_err(|e| {
                sph_core::SolverError::Unsupported(format!(
                    "cannot start {threads} rayon threads: {e}"
                ))
            })?;
        Ok(Self {
            pool: Some(Arc::new(pool)),
        })
    }

    fn run<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(p) => p.install(f),
            None => f(),
        }
    }
}

impl Executor for Rayon {
    fn name(&self) -> &'static str {
        "rayon"
    }

    fn threads(&self) -> usize {
        self.pool
            .as_ref()
            .map_or_else(rayon::current_num_threads, |p| p.current_num_threads())
    }

    fn for_chunks<A, F>(&self, out: &mut [A], f: F)
    where
        A: Send,
        F: Fn(usize, &mut [A]) + Sync + Send,
    {
        self.run(|| {
            out.par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, s)| f(c * CHUNK, s))
        });
    }

    fn for_chunks2<A, B, R, F>(&self, a: &mut [A], b: &mut [B], f: F) -> Vec<R>
    where
        A: Send,
        B: Send,
        R: Send,
        F: Fn(usize, &mut [A], &mut [B]) -> R + Sync + Send,
    {
        self.run(|| {
            a.par_chunks_mut(CHUNK)
                .zip(b.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(c, (sa, sb))| f(c * CHUNK, sa, sb))
                .collect()
        })
    }

    fn map_chunks<R, F>(&self, n: usize, f: F) -> Vec<R>
    where
        R: Send,
        F: Fn(Range<usize>) -> R + Sync + Send,
    {
        self.run(|| {
            (0..n.div_ceil(CHUNK))
                .into_par_iter()
                .map(|c| f(chunk_range(c, n)))
                .collect()
        })
    }

    fn for_each<A, F>(&self, items: &mut [A], f: F)
    where
        A: Send,
        F: Fn(usize, &mut A) + Sync + Send,
    {
        self.run(|| items.par_iter_mut().enumerate().for_each(|(k, a)| f(k, a)));
    }

    fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(p) => p.install(f),
            // rayon's scope runs its body on a thread of the global pool.
            None => rayon::scope(|_| f()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn squares<X: Executor>(x: &X) -> (Vec<u64>, Vec<u64>) {
        let mut out = vec![0u64; 3 * CHUNK + 7];
        x.for_chunks(&mut out, |start, s| {
            for (k, v) in s.iter_mut().enumerate() {
                *v = ((start + k) as u64).pow(2);
            }
        });
        let sums = x.map_chunks(out.len(), |r| r.map(|i| i as u64).sum());
        (out, sums)
    }

    #[test]
    fn serial_and_rayon_fill_and_reduce_identically() {
        let s = squares(&Serial);
        for threads in [1, 2, 7] {
            assert_eq!(squares(&Rayon::with_threads(threads).unwrap()), s);
        }
        assert_eq!(s.1.len(), 4);
    }
}
