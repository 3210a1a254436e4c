//! Neighbour lists by counting sort into cells: a dense grid over the
//! particles' bounding box where it is small enough, spatial hashing
//! otherwise.

use crate::executor::{CHUNK, Executor};
use crate::spatial_hash::{Cell, SpatialHash, stencil};
use filter::Filter;
use nalgebra::SVector;
use sph_core::lanes::Simd;
use sph_core::{Domain, NeighbourStats, Real};
use std::ops::Range;

mod filter;

/// Neighbours of one chunk of [`CHUNK`] consecutive particles, in CSR form,
/// with the chunk's scratch (kept between steps: no allocation once warm).
#[derive(Clone, Debug, Default)]
struct ChunkList {
    offsets: Vec<u32>,
    /// The lists, back to back; past the last offset, scratch (kept from
    /// build to build, so the filter writes into storage it need not
    /// clear).
    indices: Vec<u32>,
    candidates: Vec<u32>,
    /// The candidates' coordinates axis by axis, then their squared
    /// distances to the particle being filtered: `T` words (f32 or f64)
    /// held in `f64` storage, so that the list needs no precision
    /// parameter.
    words: Vec<f64>,
    seen: Vec<usize>,
    /// The kept candidates' squared distances, in list order, for the
    /// particle being filtered (`T` words).
    kept_d2: Vec<f64>,
    /// Each particle's [`ListSum`] at the last build that had one (`T`
    /// words).
    sums: Vec<f64>,
    /// Candidates tested against the support at the last build.
    tested: usize,
}

impl ChunkList {
    /// The indices the offsets cover.
    fn used(&self) -> &[u32] {
        &self.indices[..self.offsets.last().map_or(0, |&e| e as usize)]
    }
}

impl PartialEq for ChunkList {
    fn eq(&self, other: &Self) -> bool {
        self.offsets == other.offsets && self.used() == other.used()
    }
}

/// For each particle, every particle (itself included) closer than h, in a
/// deterministic order: stencil cell by stencil cell, and by index within a
/// cell (in the dense box; where the hash numbers the cells, two stencil
/// cells that share a bucket come together, at the first one's place). Stored as one CSR block per chunk of particles, so that chunks are
/// built in parallel and never copied; there is no fixed capacity per cell
/// or per particle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NeighbourList {
    chunks: Vec<ChunkList>,
    len: usize,
    /// Whether the last build computed a [`ListSum`] for every particle.
    summed: bool,
}

impl NeighbourList {
    /// Neighbours of particle `i`.
    #[inline]
    #[must_use]
    pub fn of(&self, i: usize) -> &[u32] {
        let c = &self.chunks[i / CHUNK];
        let k = i % CHUNK;
        &c.indices[c.offsets[k] as usize..c.offsets[k + 1] as usize]
    }

    /// Particle `i`'s sum from the last build, where that build summed
    /// over the fresh lists ([`crate::physics::lists_and_densities`]);
    /// `None` otherwise.
    #[inline]
    #[must_use]
    pub fn sum<T: Real>(&self, i: usize) -> Option<T> {
        if !self.summed {
            return None;
        }
        let c = &self.chunks[i / CHUNK];
        Some(bytemuck::cast_slice::<f64, T>(&c.sums)[i % CHUNK])
    }

    /// Whether the last build computed a sum for every particle
    /// ([`sum`](Self::sum)).
    #[must_use]
    pub fn has_sums(&self) -> bool {
        self.summed
    }

    /// Number of particles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no particles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Total number of (ordered) pairs, self-pairs included.
    #[must_use]
    pub fn pairs(&self) -> usize {
        self.chunks.iter().map(|c| c.used().len()).sum()
    }

    /// Candidate pairs the last build tested against the support (the
    /// particles of the `3^D` cells around each particle): the neighbour
    /// search's work.
    #[must_use]
    pub fn candidates(&self) -> usize {
        self.chunks.iter().map(|c| c.tested).sum()
    }

    /// Minimum, mean and maximum neighbour count.
    #[must_use]
    pub fn stats(&self) -> NeighbourStats {
        let mut s = NeighbourStats {
            min: u32::MAX,
            mean: 0.0,
            max: 0,
        };
        for c in &self.chunks {
            for w in c.offsets.windows(2) {
                let n = w[1] - w[0];
                s.min = s.min.min(n);
                s.max = s.max.max(n);
            }
        }
        if self.len == 0 {
            s.min = 0;
        } else {
            s.mean = self.pairs() as f64 / self.len as f64;
        }
        s
    }
}

/// The grid of one step: particles counting-sorted by bucket.
#[derive(Clone, Debug, Default)]
pub struct Grid<const D: usize> {
    cells: Vec<Cell<D>>,
    buckets: Vec<u32>,
    start: Vec<u32>,
    fill: Vec<u32>,
    sorted: Vec<u32>,
}

impl<const D: usize> Grid<D> {
    /// The buckets (dense grid cells, or hash table entries) at the last
    /// build.
    #[must_use]
    pub fn buckets(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// The cell of each particle, as computed by the last build.
    #[must_use]
    pub fn cells(&self) -> &[Cell<D>] {
        &self.cells
    }
}

/// Cells of side at least `h`: `floor(x / h)` on open axes; on a periodic
/// axis of length `L`, `n = floor(L / h)` cells of side `L / n` counted
/// from the domain's lower face, and a stencil cell past either end wraps
/// to the other (with fewer than three cells the stencil meets a cell
/// twice, and its bucket is visited once).
#[derive(Debug)]
struct Cells<T, const D: usize> {
    hash: SpatialHash<T>,
    /// The dense grid the cells are numbered in, where the sort chose one.
    dense: Option<DenseBox<D>>,
    periodic: [bool; D],
    lower: SVector<T, D>,
    /// Cells per periodic axis, and cells per unit length.
    count: [i64; D],
    per_length: [T; D],
}

impl<T: Real, const D: usize> Cells<T, D> {
    fn new(domain: &Domain<T, D>, h: T, n: usize) -> Self {
        let cells = domain.periodic_cells(h);
        Self {
            hash: SpatialHash::new(h, n),
            dense: None,
            periodic: domain.periodic(),
            lower: *domain.lower(),
            count: cells.map(|c| c.map_or(0, |(n, _)| n)),
            per_length: cells.map(|c| c.map_or(T::zero(), |(_, p)| p)),
        }
    }

    #[inline]
    fn cell(&self, x: &SVector<T, D>) -> Cell<D> {
        let mut c = self.hash.cell(x);
        for k in 0..D {
            if self.periodic[k] {
                let v = ((x[k] - self.lower[k]) * self.per_length[k])
                    .floor()
                    .as_f64() as i64;
                c[k] = v.clamp(0, self.count[k] - 1);
            }
        }
        c
    }

    /// The bucket of cell `c`: its row-major index in the dense box (one
    /// past the box's cells for a cell outside it, a bucket that stays
    /// empty), or its hash.
    #[inline]
    fn bucket(&self, c: &Cell<D>) -> usize {
        match &self.dense {
            Some(b) => b.index(c),
            None => self.hash.bucket(c),
        }
    }

    /// The number of buckets.
    fn buckets(&self) -> usize {
        match &self.dense {
            Some(b) => b.cells + 1,
            None => self.hash.buckets(),
        }
    }

    /// Cell `c` moved by stencil offset `o`, wrapped on periodic axes.
    #[inline]
    fn offset(&self, c: &Cell<D>, o: &Cell<D>) -> Cell<D> {
        std::array::from_fn(|k| {
            let v = c[k].wrapping_add(o[k]);
            if self.periodic[k] {
                v.rem_euclid(self.count[k])
            } else {
                v
            }
        })
    }
}

/// A box of cells numbered row-major (axis 0 fastest): the particles'
/// bounding box of cells on open axes (a stencil cell beyond it is
/// empty), every cell of a periodic axis (where the stencil wraps). Neighbouring cells along axis 0 are neighbouring buckets, so a
/// stencil row's buckets and their particles lie together in memory,
/// where a hash scatters them over the table (on the 1e5-particle 2D dam
/// break the bucket starts' cache misses were a fifth of the search).
#[derive(Clone, Copy, Debug)]
struct DenseBox<const D: usize> {
    lower: Cell<D>,
    dims: [i64; D],
    cells: usize,
}

/// The dense box is used where it has at most this many cells a particle
/// (the hash table has 2 to 4 buckets a particle).
const DENSE_CELLS_PER_PARTICLE: usize = 4;

impl<const D: usize> DenseBox<D> {
    /// The box of cells `lo..=hi` (`0..count` on periodic axes), or
    /// `None` where it would hold more than `max_cells` cells.
    fn around(
        lo: Cell<D>,
        hi: Cell<D>,
        periodic: [bool; D],
        count: [i64; D],
        max_cells: usize,
    ) -> Option<Self> {
        let mut lower = [0i64; D];
        let mut dims = [0i64; D];
        let mut cells: usize = 1;
        for k in 0..D {
            let (a, b) = if periodic[k] {
                (0, count[k] - 1)
            } else {
                (lo[k], hi[k])
            };
            lower[k] = a;
            dims[k] = b.checked_sub(a)?.checked_add(1)?;
            cells = cells.checked_mul(usize::try_from(dims[k]).ok()?)?;
            if cells > max_cells {
                return None;
            }
        }
        Some(Self { lower, dims, cells })
    }

    /// Row-major index of cell `c`; `cells` (the empty bucket) outside.
    #[inline]
    fn index(&self, c: &Cell<D>) -> usize {
        let mut index = 0i64;
        for k in (0..D).rev() {
            let v = c[k].wrapping_sub(self.lower[k]);
            if !(0..self.dims[k]).contains(&v) {
                return self.cells;
            }
            index = index * self.dims[k] + v;
        }
        index as usize
    }
}

/// Builds the grid (count, exclusive prefix sum, scatter) and the neighbour
/// lists of `x` for support `h` into `list`, reusing its storage; pair
/// distances come from `domain` ([`Domain::displacement`]).
///
/// Particles are kept in cell order by the periodic Z-order reorder, so
/// consecutive particles mostly share a cell: the candidates of a cell are
/// gathered once and tested against each of its particles.
pub fn build<T: Real, const D: usize, X: Executor>(
    exec: &X,
    domain: &Domain<T, D>,
    x: &[SVector<T, D>],
    h: T,
    grid: &mut Grid<D>,
    list: &mut NeighbourList,
) {
    build_on::<T, D, X, NoSum>(Isa::Best, exec, domain, x, h, grid, list, None);
}

/// A sum over each particle's neighbours, `f(r_ij^2)` weighted by what
/// the neighbour carries, computed by [`build_on`] as each list is
/// filtered, while the list and its squared distances are in cache (the
/// summed density: `physics::lists_and_densities`).
pub(crate) trait ListSum<T: Real>: Sync {
    /// Particle `i`'s sum over its `neighbours` (list order, itself
    /// included) at squared distances `d2`, under instruction set `simd`.
    fn sum<S: Simd>(&self, simd: S, i: usize, neighbours: &[u32], d2: &[T]) -> T;
}

/// No sum.
enum NoSum {}

impl<T: Real> ListSum<T> for NoSum {
    fn sum<S: Simd>(&self, _: S, _: usize, _: &[u32], _: &[T]) -> T {
        match *self {}
    }
}

/// The instruction set the list build runs its filter and sums under.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Isa {
    /// AVX2 where the machine has it (detected at run time), else scalar.
    Best,
    /// The scalar filter and sums, whatever the machine has (for the tests
    /// of the fallback).
    #[cfg_attr(not(test), allow(dead_code))]
    Scalar,
}

/// [`build`] under `isa`, and where `sum` is given, its value for every
/// particle's fresh list, read back with [`NeighbourList::sum`]. The lists
/// are [`build`]'s, bit for bit, and the squared distances those of
/// `Domain::displacement`'s `norm_squared`.
#[allow(clippy::too_many_arguments)] // build's, the instruction set and the sum
pub(crate) fn build_on<T: Real, const D: usize, X: Executor, L: ListSum<T>>(
    isa: Isa,
    exec: &X,
    domain: &Domain<T, D>,
    x: &[SVector<T, D>],
    h: T,
    grid: &mut Grid<D>,
    list: &mut NeighbourList,
    sum: Option<&L>,
) {
    let n = x.len();
    let cells = sort(exec, domain, x, h, grid);
    let offsets = stencil::<D>();
    let h2 = h * h;
    let periodic = domain.periodic();
    let ctx = Context {
        domain,
        x,
        h2,
        periodic,
        cells: &cells,
        offsets: &offsets,
        grid: &*grid,
    };
    list.len = n;
    list.summed = sum.is_some();
    list.chunks
        .resize_with(n.div_ceil(CHUNK), ChunkList::default);
    exec.for_each(&mut list.chunks, |c, chunk| {
        let range = c * CHUNK..((c + 1) * CHUNK).min(n);
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = pulp::x86::V3::try_new().filter(|_| isa == Isa::Best) {
            // The whole chunk under AVX2, so that the distance loops
            // vectorise eight lanes wide too (each lane's arithmetic is
            // the scalar one: no contraction, the same bits).
            return v3.vectorize(|| ctx.fill(filter::Avx2(v3), range, chunk, sum));
        }
        ctx.fill(filter::Scalar, range, chunk, sum);
    });
    list.chunks.truncate(n.div_ceil(CHUNK));
}

/// What the list build of every chunk reads.
struct Context<'a, T, const D: usize> {
    domain: &'a Domain<T, D>,
    x: &'a [SVector<T, D>],
    h2: T,
    periodic: [bool; D],
    cells: &'a Cells<T, D>,
    offsets: &'a [Cell<D>],
    grid: &'a Grid<D>,
}

impl<T: Real, const D: usize> Context<'_, T, D> {
    /// The lists of particles `range` into `chunk`, the support test by
    /// `filter`.
    #[inline(always)]
    fn fill<F: Filter, L: ListSum<T>>(
        &self,
        filter: F,
        range: Range<usize>,
        chunk: &mut ChunkList,
        sum: Option<&L>,
    ) {
        let Self {
            domain,
            x,
            h2,
            periodic,
            cells: cell_map,
            offsets,
            grid: grid_ref,
        } = *self;
        chunk.offsets.clear();
        chunk.offsets.push(0);
        chunk.tested = 0;
        if sum.is_some() {
            axis_words::<T>(&mut chunk.sums, range.len());
        }
        let first = range.start;
        let mut cell = None;
        for i in range {
            let ci = grid_ref.cells[i];
            if cell != Some(ci) {
                cell = Some(ci);
                chunk.candidates.clear();
                chunk.seen.clear();
                for o in offsets {
                    let c = cell_map.offset(&ci, o);
                    let b = cell_map.bucket(&c);
                    // Two stencil cells may share a bucket; visit it once.
                    if chunk.seen.contains(&b) {
                        continue;
                    }
                    chunk.seen.push(b);
                    // A bucket holds a handful of particles: copied one by
                    // one, not through a library `memmove` per bucket.
                    let bucket = &grid_ref.sorted
                        [grid_ref.start[b] as usize..grid_ref.start[b + 1] as usize];
                    for &j in bucket {
                        chunk.candidates.push(j);
                    }
                }
                // The cell's candidates' coordinates, gathered once for the
                // cell's particles (about (h / dx)^D of them) and laid out
                // axis by axis, so that the distance loop below reads them
                // in order and runs several candidates a lane. (A particle
                // is always among its own cell's candidates; the `max(1)`s
                // only keep an empty set from being a zero chunk size.)
                let words = axis_words::<T>(&mut chunk.words, (D + 1) * chunk.candidates.len());
                let len = chunk.candidates.len();
                for (k, axis) in words[..D * len].chunks_exact_mut(len.max(1)).enumerate() {
                    for (w, &j) in axis.iter_mut().zip(&chunk.candidates) {
                        *w = x[j as usize][k];
                    }
                }
            }
            // The squared distance to each candidate, axis by axis: `((0 +
            // r_0^2) + r_1^2) + r_2^2`, nalgebra's `norm_squared` of
            // `Domain::displacement` bit for bit (for D <= 3, which is
            // `(r_0^2 + r_1^2) + r_2^2`), so the lists are those of a
            // pair-by-pair test.
            let xi = x[i];
            let len = chunk.candidates.len();
            chunk.tested += len;
            let words = axis_words::<T>(&mut chunk.words, (D + 1) * len);
            let (coords, d2) = words.split_at_mut(D * len);
            d2.fill(T::zero());
            for (k, axis) in coords.chunks_exact(len.max(1)).enumerate() {
                let xk = xi[k];
                if periodic[k] {
                    for (d, &c) in d2.iter_mut().zip(axis) {
                        let r = domain.component(k, xk - c);
                        *d += r * r;
                    }
                } else {
                    for (d, &c) in d2.iter_mut().zip(axis) {
                        let r = xk - c;
                        *d += r * r;
                    }
                }
            }
            let mut end = *chunk.offsets.last().unwrap_or(&0) as usize;
            if chunk.indices.len() < end + len {
                chunk.indices.resize(end + len, 0);
            }
            let out = &mut chunk.indices[end..end + len];
            match sum {
                None => end += filter.keep(&chunk.candidates, d2, h2, out, None),
                Some(sum) => {
                    let kd = axis_words::<T>(&mut chunk.kept_d2, len);
                    let kept = filter.keep(&chunk.candidates, d2, h2, out, Some(&mut *kd));
                    let value = sum.sum(filter.simd(), i, &out[..kept], &kd[..kept]);
                    axis_words::<T>(&mut chunk.sums, i - first + 1)[i - first] = value;
                    end += kept;
                }
            }
            chunk.offsets.push(end as u32);
        }
    }
}

/// The first `len` words of `words` as `T`, growing it where it is
/// shorter (its contents are scratch, overwritten by the caller).
#[inline(always)]
fn axis_words<T: Real>(words: &mut Vec<f64>, len: usize) -> &mut [T] {
    let need = (len * size_of::<T>()).div_ceil(size_of::<f64>());
    if words.len() < need {
        words.resize(need, 0.0);
    }
    &mut bytemuck::cast_slice_mut::<f64, T>(&mut words[..need])[..len]
}

/// Sorts `x` into `grid`'s cells of side at least `h` (count, exclusive
/// prefix sum, stable scatter), and returns the cell map it used.
fn sort<T: Real, const D: usize, X: Executor>(
    exec: &X,
    domain: &Domain<T, D>,
    x: &[SVector<T, D>],
    h: T,
    grid: &mut Grid<D>,
) -> Cells<T, D> {
    let n = x.len();
    let mut cells = Cells::new(domain, h, n);
    grid.cells.resize(n, [0; D]);
    grid.buckets.resize(n, 0);
    {
        let cell_map = &cells;
        exec.for_chunks(&mut grid.cells, |start, out| {
            for (k, c) in out.iter_mut().enumerate() {
                *c = cell_map.cell(&x[start + k]);
            }
        });
    }
    // The cells' bounding box (min and max per axis are exact in any
    // order, so serial and rayon choose alike).
    let cell_of = &grid.cells;
    let empty = ([i64::MAX; D], [i64::MIN; D]);
    let bounds = exec.map_chunks(n, |range| {
        range.fold(empty, |acc, i| widen(acc, &cell_of[i], &cell_of[i]))
    });
    if n > 0 {
        let (lo, hi) = bounds.iter().fold(empty, |acc, (a, b)| widen(acc, a, b));
        cells.dense = DenseBox::around(
            lo,
            hi,
            cells.periodic,
            cells.count,
            DENSE_CELLS_PER_PARTICLE * n,
        );
    }
    let cell_map = &cells;
    let cell_of = &grid.cells;
    exec.for_chunks(&mut grid.buckets, |start, out| {
        for (k, b) in out.iter_mut().enumerate() {
            *b = cell_map.bucket(&cell_of[start + k]) as u32;
        }
    });
    // Counting sort by bucket. Serial: O(n) integer work, and a stable
    // scatter keeps indices ascending within a bucket.
    grid.start.clear();
    let buckets = cells.buckets();
    grid.start.resize(buckets + 1, 0);
    for &b in &grid.buckets {
        grid.start[b as usize + 1] += 1;
    }
    for b in 0..buckets {
        grid.start[b + 1] += grid.start[b];
    }
    grid.sorted.resize(n, 0);
    grid.fill.clear();
    grid.fill.extend_from_slice(&grid.start);
    for (i, &b) in grid.buckets.iter().enumerate() {
        grid.sorted[grid.fill[b as usize] as usize] = i as u32;
        grid.fill[b as usize] += 1;
    }
    cells
}

/// The box of cells `lo..=hi` widened to hold `a..=b`, axis by axis.
#[inline]
fn widen<const D: usize>(
    (mut lo, mut hi): (Cell<D>, Cell<D>),
    a: &Cell<D>,
    b: &Cell<D>,
) -> (Cell<D>, Cell<D>) {
    for k in 0..D {
        lo[k] = lo[k].min(a[k]);
        hi[k] = hi[k].max(b[k]);
    }
    (lo, hi)
}

/// Points queried against particles sorted into a grid: for each point,
/// the particles of the `3^D` cells around it (each bucket once), in the
/// order the neighbour lists use.
#[derive(Debug)]
pub struct PointQuery<'a, T, const D: usize> {
    cells: Cells<T, D>,
    grid: &'a Grid<D>,
    offsets: Vec<Cell<D>>,
}

impl<'a, T: Real, const D: usize> PointQuery<'a, T, D> {
    /// Sorts `x` into `grid` for support `h` and returns the query over it.
    pub fn new<X: Executor>(
        exec: &X,
        domain: &Domain<T, D>,
        x: &[SVector<T, D>],
        h: T,
        grid: &'a mut Grid<D>,
    ) -> Self {
        let cells = sort(exec, domain, x, h, grid);
        Self {
            cells,
            grid,
            offsets: stencil::<D>(),
        }
    }

    /// Calls `f(j)` for every particle `j` in the cells around `point`
    /// (those within `h` of it among them); `seen` is scratch.
    pub fn candidates(&self, point: &SVector<T, D>, seen: &mut Vec<usize>, mut f: impl FnMut(u32)) {
        let c = self.cells.cell(point);
        seen.clear();
        for o in &self.offsets {
            let b = self.cells.bucket(&self.cells.offset(&c, o));
            if seen.contains(&b) {
                continue;
            }
            seen.push(b);
            let (lo, hi) = (self.grid.start[b] as usize, self.grid.start[b + 1] as usize);
            self.grid.sorted[lo..hi].iter().for_each(|&j| f(j));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::executor::Serial;
    use nalgebra::Vector2;

    /// The serial lists of `x` in an open domain for support `h`, sorted
    /// into `grid`.
    fn open_lists<const D: usize>(
        x: &[SVector<f64, D>],
        h: f64,
        grid: &mut Grid<D>,
    ) -> NeighbourList {
        let mut list = NeighbourList::default();
        build(&Serial, &Domain::open(), x, h, grid, &mut list);
        list
    }

    #[test]
    fn pair_at_distance_below_h_is_found_both_ways() {
        let x = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(0.09, 0.0),
            Vector2::new(0.3, 0.0),
        ];
        let list = open_lists(&x, 0.1, &mut Grid::default());
        assert_eq!(list.of(0), &[0, 1]);
        assert_eq!(list.of(1), &[0, 1]);
        assert_eq!(list.of(2), &[2]);
    }

    /// In the dense box each list is in the documented order: stencil
    /// cell by stencil cell ([`stencil`]'s order), and by index within a
    /// cell (which a hash keeps only where no two stencil cells share a
    /// bucket).
    #[test]
    fn dense_lists_run_stencil_cell_by_cell_then_by_index() {
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let x: Vec<SVector<f64, 3>> = (0..1500)
            .map(|_| SVector::from_fn(|_, _| 1.3 * next()))
            .collect();
        let h = 0.1;
        let mut grid = Grid::default();
        let list = open_lists(&x, h, &mut grid);
        assert!(
            grid.buckets() <= 4 * x.len() + 1,
            "the dense box was not taken"
        );
        let cell =
            |p: &SVector<f64, 3>| -> Cell<3> { std::array::from_fn(|k| (p[k] / h).floor() as i64) };
        for (i, xi) in x.iter().enumerate() {
            let ci = cell(xi);
            let mut want = Vec::new();
            for o in stencil::<3>() {
                let c: Cell<3> = std::array::from_fn(|k| ci[k] + o[k]);
                want.extend(
                    (0..x.len() as u32)
                        .filter(|&j| cell(&x[j as usize]) == c)
                        .filter(|&j| (x[j as usize] - xi).norm_squared() < h * h),
                );
            }
            assert_eq!(list.of(i), &want[..], "particle {i}");
        }
    }

    /// A compact cloud is numbered in its dense box (its cells' bounding
    /// box: buckets = box cells + the empty one), a far-flung one
    /// by the hash (a power-of-two table), and a point query outside the
    /// box meets only the empty bucket.
    #[test]
    fn compact_clouds_take_the_dense_box_and_far_flung_ones_the_hash() {
        let compact: Vec<_> = (0..40)
            .map(|k| Vector2::new(0.01 * f64::from(k % 8), 0.01 * f64::from(k / 8)))
            .collect();
        let mut grid = Grid::default();
        let list = open_lists(&compact, 0.1, &mut grid);
        // Cells 0 (0.07 / 0.1 = 0) on axis 0, 0 (0.04 / 0.1) on axis 1:
        // one cell.
        assert_eq!(grid.buckets(), 1 + 1);
        assert!(list.of(0).len() == 40);
        let query = PointQuery::new(&Serial, &Domain::open(), &compact, 0.1, &mut grid);
        let mut found = 0;
        query.candidates(&Vector2::new(5.0, 5.0), &mut Vec::new(), |_| found += 1);
        assert_eq!(found, 0);
        query.candidates(&Vector2::new(0.05, 0.05), &mut Vec::new(), |_| found += 1);
        assert_eq!(found, 40);
        let far = vec![Vector2::new(0.0, 0.0), Vector2::new(1e6, -1e6)];
        let list = open_lists(&far, 0.1, &mut grid);
        assert_eq!(grid.buckets(), 4);
        assert_eq!(list.of(0), &[0]);
        assert_eq!(list.of(1), &[1]);
    }
}
