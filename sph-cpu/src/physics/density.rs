//! Density: by summation, and the continuity equation's rate.

use super::pairs::for_each_pair;
use crate::executor::Executor;
use crate::neighbour_search::{self, Grid, Isa, ListSum, NeighbourList};
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::kernels::{Kernel, KernelVisitor};
use sph_core::lanes::{Arch, BLOCK, Lanes, Scalar, Simd, WithSimd, join};
use sph_core::model::{Continuity, Model};
use sph_core::{Displace, Domain, Real};
use std::marker::PhantomData;

/// `rho_i = sum_j m_j W(|x_i - x_j|)` over the neighbours (i itself
/// included), plus the wall's share when the boundary model has one: one
/// particle's [`densities`].
#[inline]
#[allow(clippy::too_many_arguments)] // the particle state, split by field
pub fn density<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    i: usize,
    neighbours: &[u32],
    x: &[SVector<T, D>],
    m: &[T],
    wall: Option<&WallSample<T, D>>,
) -> T {
    let mut rho = [T::zero()];
    let sum = Sum {
        disp,
        start: i,
        lists: |_| neighbours,
        x,
        m,
    };
    sum.into(model, &mut rho);
    rho[0] + wall.map_or(T::zero(), |s| walls.density(s))
}

/// The summed densities of particles `start..start + rho.len()` into
/// `rho`: each `sum_j m_j W(|x_i - x_j|)` over its neighbours in `lists`
/// (i itself included), by lanes ([`sph_core::lanes`]: neighbour `k` of a
/// list adds to partial sum `k % BLOCK`, the partials joined in order), plus
/// the walls' share where `wall` has a sample.
#[inline]
#[allow(clippy::too_many_arguments)] // the particle state, split by field
pub fn densities<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    start: usize,
    lists: &NeighbourList,
    x: &[SVector<T, D>],
    m: &[T],
    wall: &[Option<WallSample<T, D>>],
    rho: &mut [T],
) {
    let sum = Sum {
        disp,
        start,
        lists: |i| lists.of(i),
        x,
        m,
    };
    sum.into(model, rho);
    add_walls(walls, start, wall, rho);
}

/// [`densities`] with each mass weighted by `weight` (the relaxation
/// scheme's `sum_j m_j s_j W_ij`), plus the walls' share.
#[inline]
#[allow(clippy::too_many_arguments)] // the particle state, split by field
pub fn weighted_densities<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    start: usize,
    lists: &NeighbourList,
    x: &[SVector<T, D>],
    (m, weight): (&[T], &[T]),
    wall: &[Option<WallSample<T, D>>],
    rho: &mut [T],
) {
    let sum = Sum {
        disp,
        start,
        lists: |i| lists.of(i),
        x,
        m: (m, weight),
    };
    sum.into(model, rho);
    add_walls(walls, start, wall, rho);
}

/// [`densities`] from the sums that [`lists_and_densities`] left in
/// `lists` (built at the current positions, with this model's kernel and
/// these masses), plus the walls' share: no pass over the pairs. Lists
/// built without sums give NaN, which the density check stops the step
/// on.
#[inline]
pub fn listed_densities<T: Real, const D: usize>(
    walls: &Walls<T, D>,
    start: usize,
    lists: &NeighbourList,
    wall: &[Option<WallSample<T, D>>],
    rho: &mut [T],
) {
    for (k, r) in rho.iter_mut().enumerate() {
        *r = lists.sum(start + k).unwrap_or_else(|| T::of(f64::NAN));
    }
    add_walls(walls, start, wall, rho);
}

/// The density-map walls' share added to `rho` (particles from `start`).
#[inline]
fn add_walls<T: Real, const D: usize>(
    walls: &Walls<T, D>,
    start: usize,
    wall: &[Option<WallSample<T, D>>],
    rho: &mut [T],
) {
    for (k, r) in rho.iter_mut().enumerate() {
        if let Some(s) = wall.get(start + k).and_then(Option::as_ref) {
            *r += walls.density(s);
        }
    }
}

/// The mass particle `j` contributes to a density sum.
trait MassOf<T>: Copy {
    fn mass(&self, j: usize) -> T;
}

impl<T: Real> MassOf<T> for &[T] {
    #[inline(always)]
    fn mass(&self, j: usize) -> T {
        self[j]
    }
}

/// Masses weighted per particle.
impl<T: Real> MassOf<T> for (&[T], &[T]) {
    #[inline(always)]
    fn mass(&self, j: usize) -> T {
        self.0[j] * self.1[j]
    }
}

/// The fluid part of the sums of particles from `start`: their lists,
/// positions and masses.
#[derive(Clone, Copy)]
struct Sum<'a, T: Real, const D: usize, P, L, M> {
    disp: P,
    start: usize,
    lists: L,
    x: &'a [SVector<T, D>],
    m: M,
}

impl<'a, T, const D: usize, P, L, M> Sum<'a, T, D, P, L, M>
where
    T: Real,
    P: Displace<T, D>,
    L: Fn(usize) -> &'a [u32] + Copy,
    M: MassOf<T>,
{
    /// The sums into `out`, the kernel matched once and the instruction
    /// set chosen once for all of them.
    #[inline]
    fn into(self, model: &Model<T, D>, out: &mut [T]) {
        model.density.kernel.visit(ByKernel { sum: self, out });
    }
}

/// [`Sum::into`] with the concrete kernel.
struct ByKernel<'a, 'o, T: Real, const D: usize, P, L, M> {
    sum: Sum<'a, T, D, P, L, M>,
    out: &'o mut [T],
}

impl<'a, T, const D: usize, P, L, M> KernelVisitor<T, D> for ByKernel<'a, '_, T, D, P, L, M>
where
    T: Real,
    P: Displace<T, D>,
    L: Fn(usize) -> &'a [u32] + Copy,
    M: MassOf<T>,
{
    type Output = ();
    #[inline]
    fn visit<K: Kernel<T, D>>(self, kernel: &K) {
        Arch::new().dispatch(ByLanes {
            sum: self.sum,
            kernel,
            out: self.out,
        });
    }
}

/// [`Sum::into`] under the instruction set pulp dispatches to.
struct ByLanes<'a, 'o, 'k, T: Real, const D: usize, P, L, M, K> {
    sum: Sum<'a, T, D, P, L, M>,
    kernel: &'k K,
    out: &'o mut [T],
}

impl<'a, T, const D: usize, P, L, M, K> WithSimd for ByLanes<'a, '_, '_, T, D, P, L, M, K>
where
    T: Real,
    P: Displace<T, D>,
    L: Fn(usize) -> &'a [u32] + Copy,
    M: MassOf<T>,
    K: Kernel<T, D>,
{
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let l = Lanes::<S, T>::new(simd);
        match l.per_block() {
            Some(vectors) => self.run(l, vectors),
            None => self.run(Lanes::<Scalar, T>::new(Scalar::new()), BLOCK),
        }
    }
}

impl<'a, T, const D: usize, P, L, M, K> ByLanes<'a, '_, '_, T, D, P, L, M, K>
where
    T: Real,
    P: Displace<T, D>,
    L: Fn(usize) -> &'a [u32] + Copy,
    M: MassOf<T>,
    K: Kernel<T, D>,
{
    /// The sums with `vectors` vectors of `l` to a block: each block's
    /// squared distances and masses gathered in list order (the
    /// displacements through the domain's wrap, as [`for_each_pair`]
    /// forms them), then roots, kernel values and products by lanes. A
    /// short block's missing neighbours have mass 0: they add +0.
    #[inline(always)]
    fn run<S: Simd>(self, l: Lanes<S, T>, vectors: usize) {
        let Sum {
            disp,
            start,
            lists,
            x,
            m,
        } = self.sum;
        for (k, out) in self.out.iter_mut().enumerate() {
            let i = start + k;
            let xi = x[i];
            let list = lists(i);
            *out = lane_sum(l, vectors, self.kernel, list.len(), |b| {
                let j = list[b] as usize;
                (disp.displacement(&xi, &x[j]).norm_squared(), m.mass(j))
            });
        }
    }
}

/// `sum_k mass_k W(sqrt(d2_k))` over a particle's `n` neighbours, `pair(k)
/// = (d2_k, mass_k)` in list order, by lanes with `vectors` vectors of `l`
/// to a block: each block's squared distances and masses gathered, then
/// roots, kernel values and products by lanes. A short block's missing
/// neighbours have mass 0: they add +0.
#[inline(always)]
fn lane_sum<S: Simd, T: Real, const D: usize, K: Kernel<T, D>>(
    l: Lanes<S, T>,
    vectors: usize,
    kernel: &K,
    n: usize,
    mut pair: impl FnMut(usize) -> (T, T),
) -> T {
    let mut acc = [l.splat(T::zero()); BLOCK];
    let (mut d2, mut mass) = ([T::zero(); BLOCK], [T::zero(); BLOCK]);
    for start in (0..n).step_by(BLOCK) {
        let len = BLOCK.min(n - start);
        for b in 0..len {
            (d2[b], mass[b]) = pair(start + b);
        }
        mass[len..].fill(T::zero());
        add_block(l, vectors, kernel, &mut acc, &d2, &mass);
    }
    joined(l, vectors, &acc)
}

/// One block's `mass W(sqrt(d2))` added to the partial sums `acc` (the
/// block's first `vectors` vectors of `l`).
#[inline(always)]
fn add_block<S: Simd, T: Real, const D: usize, K: Kernel<T, D>>(
    l: Lanes<S, T>,
    vectors: usize,
    kernel: &K,
    acc: &mut [T::V<S>; BLOCK],
    d2: &[T],
    mass: &[T; BLOCK],
) {
    let w = l.width();
    for (v, a) in acc.iter_mut().enumerate().take(vectors) {
        let lanes = v * w..(v + 1) * w;
        let wij = kernel.w_lanes(l, l.sqrt(l.load(&d2[lanes.clone()])));
        *a = l.add(*a, l.mul(l.load(&mass[lanes]), wij));
    }
}

/// The partial sums `acc` joined in block order ([`join`]).
#[inline(always)]
fn joined<S: Simd, T: Real>(l: Lanes<S, T>, vectors: usize, acc: &[T::V<S>; BLOCK]) -> T {
    let w = l.width();
    let mut partials = [T::zero(); BLOCK];
    for (v, a) in acc.iter().enumerate().take(vectors) {
        l.store(*a, &mut partials[v * w..(v + 1) * w]);
    }
    join(&partials)
}

/// The fluid part of the summed density as a [`ListSum`]: each particle's
/// `sum_j m_j W(|x_i - x_j|)` over its fresh list, the same lanes and
/// order as [`densities`], so bit for bit its sums.
struct FluidDensity<'a, T, const D: usize, K> {
    kernel: &'a K,
    m: &'a [T],
    dimension: PhantomData<[(); D]>,
}

impl<T: Real, const D: usize, K: Kernel<T, D>> ListSum<T> for FluidDensity<'_, T, D, K> {
    #[inline(always)]
    fn sum<S: Simd>(&self, simd: S, _: usize, neighbours: &[u32], d2: &[T]) -> T {
        let l = Lanes::<S, T>::new(simd);
        match l.per_block() {
            Some(vectors) => self.by_lanes(l, vectors, neighbours, d2),
            None => self.by_lanes(
                Lanes::<Scalar, T>::new(Scalar::new()),
                BLOCK,
                neighbours,
                d2,
            ),
        }
    }
}

impl<T: Real, const D: usize, K: Kernel<T, D>> FluidDensity<'_, T, D, K> {
    /// [`lane_sum`]'s lanes and order over squared distances already in
    /// list order: a whole block's loaded where they lie and its masses
    /// gathered by value; the last, short block through arrays padded
    /// with mass 0 (and distance 0, whose kernel value is finite).
    #[inline(always)]
    fn by_lanes<S: Simd>(&self, l: Lanes<S, T>, vectors: usize, nb: &[u32], d2: &[T]) -> T {
        let mut acc = [l.splat(T::zero()); BLOCK];
        let (blocks, rest) = nb.as_chunks::<BLOCK>();
        for (k, block) in blocks.iter().enumerate() {
            let mut mass = [T::zero(); BLOCK];
            for (m, &j) in mass.iter_mut().zip(block) {
                *m = self.m[j as usize];
            }
            let d2 = &d2[k * BLOCK..(k + 1) * BLOCK];
            add_block(l, vectors, self.kernel, &mut acc, d2, &mass);
        }
        if !rest.is_empty() {
            let start = blocks.len() * BLOCK;
            let (mut tail_d2, mut mass) = ([T::zero(); BLOCK], [T::zero(); BLOCK]);
            for (b, &j) in rest.iter().enumerate() {
                tail_d2[b] = d2[start + b];
                mass[b] = self.m[j as usize];
            }
            add_block(l, vectors, self.kernel, &mut acc, &tail_d2, &mass);
        }
        joined(l, vectors, &acc)
    }
}

/// The neighbour lists of `x` for the model's support
/// ([`neighbour_search::build`]), each particle's fluid density `sum_j m_j
/// W(|x_i - x_j|)` summed as its list is filtered (by lanes over the kept
/// squared distances, read back with [`NeighbourList::sum`]): bit for bit
/// the lists of `build` and the sums of [`densities`], without a second
/// pass over the pairs.
#[allow(clippy::too_many_arguments)] // the search's inputs and outputs, and the masses
pub fn lists_and_densities<T: Real, const D: usize, X: Executor>(
    exec: &X,
    model: &Model<T, D>,
    domain: &Domain<T, D>,
    x: &[SVector<T, D>],
    m: &[T],
    grid: &mut Grid<D>,
    list: &mut NeighbourList,
) {
    lists_and_densities_on(Isa::Best, exec, model, domain, x, m, grid, list);
}

/// [`lists_and_densities`] under instruction set `isa`.
#[allow(clippy::too_many_arguments)] // lists_and_densities's, and the instruction set
fn lists_and_densities_on<T: Real, const D: usize, X: Executor>(
    isa: Isa,
    exec: &X,
    model: &Model<T, D>,
    domain: &Domain<T, D>,
    x: &[SVector<T, D>],
    m: &[T],
    grid: &mut Grid<D>,
    list: &mut NeighbourList,
) {
    struct Build<'a, T: Real, const D: usize, X> {
        isa: Isa,
        exec: &'a X,
        domain: &'a Domain<T, D>,
        h: T,
        x: &'a [SVector<T, D>],
        m: &'a [T],
        grid: &'a mut Grid<D>,
        list: &'a mut NeighbourList,
    }
    impl<T: Real, const D: usize, X: Executor> KernelVisitor<T, D> for Build<'_, T, D, X> {
        type Output = ();
        fn visit<K: Kernel<T, D>>(self, kernel: &K) {
            let sum = FluidDensity {
                kernel,
                m: self.m,
                dimension: PhantomData,
            };
            neighbour_search::build_on(
                self.isa,
                self.exec,
                self.domain,
                self.x,
                self.h,
                self.grid,
                self.list,
                Some(&sum),
            );
        }
    }
    model.density.kernel.visit(Build {
        isa,
        exec,
        domain,
        h: model.h,
        x,
        m,
        grid,
        list,
    });
}

/// The continuity equation's `d rho_i / dt` (the model's [`Continuity`]):
/// `sum_j m_j (v_i - v_j) . grad W_ij` plus the walls' rate `rho0
/// grad(Gamma) . v_i` (the time derivative of the summation's wall share at
/// rest walls), plus the density diffusion. `v` are the velocities the
/// positions will move with, `q` each particle's `rho drho/dp` (the
/// hydrostatic correction).
#[inline]
#[allow(clippy::too_many_arguments)] // the particle state, split by field
pub fn density_rate<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    c: &Continuity<T>,
    i: usize,
    neighbours: &[u32],
    x: &[SVector<T, D>],
    v: &[SVector<T, D>],
    m: &[T],
    rho: &[T],
    q: &[T],
    wall: Option<&WallSample<T, D>>,
) -> T {
    let kernel = &model.density.kernel;
    let gravity = model.gravity.unwrap_or_else(SVector::zeros);
    let mut rate = kernel.visit(Rate {
        disp,
        c,
        gravity,
        i,
        neighbours,
        x,
        v,
        m,
        rho,
        q,
    });
    if let Some(s) = wall {
        rate += walls.density_rate(s, &v[i]);
    }
    rate
}

/// The fluid part of the rate, monomorphised per kernel.
struct Rate<'a, T: Real, const D: usize, P> {
    disp: P,
    c: &'a Continuity<T>,
    gravity: SVector<T, D>,
    i: usize,
    neighbours: &'a [u32],
    x: &'a [SVector<T, D>],
    v: &'a [SVector<T, D>],
    m: &'a [T],
    rho: &'a [T],
    q: &'a [T],
}

impl<T: Real, const D: usize, P: Displace<T, D>> KernelVisitor<T, D> for Rate<'_, T, D, P> {
    type Output = T;
    #[inline]
    fn visit<K: Kernel<T, D>>(self, kernel: &K) -> T {
        let (i, c) = (self.i, self.c);
        let (vi, rhoi, qi) = (self.v[i], self.rho[i], self.q[i]);
        let half = T::of(0.5);
        let (mut flux, mut diffusion) = (T::zero(), T::zero());
        for_each_pair(self.disp, self.x[i], self.neighbours, self.x, |p| {
            let (j, r, d2) = (p.j, p.r, p.d2);
            if j == i {
                return;
            }
            // grad W_ij = r gf, r = x_i - x_j.
            let gf = kernel.grad_factor(d2.sqrt());
            flux += self.m[j] * (vi - self.v[j]).dot(&r) * gf;
            // psi_ij . grad W_ij = -2 (rho_j - rho_i - rho^H_ji) r^2 gf /
            // (r^2 + eta^2), rho^H_ji = -(q_i + q_j) / 2 g . r; dissipative:
            // minmod(excess, rho_j - rho_i), zero unless both have one sign
            // and continuous in both (so the backends' roundings agree).
            let raw = self.rho[j] - rhoi;
            let excess = raw + (qi + self.q[j]) * half * self.gravity.dot(&r);
            let excess = if !c.dissipative {
                excess
            } else if excess * raw <= T::zero() {
                T::zero()
            } else if excess.abs() < raw.abs() {
                excess
            } else {
                raw
            };
            diffusion -= excess * (self.m[j] / self.rho[j]) * d2 * gf / (d2 + c.eta2);
        });
        flux + diffusion * c.diffusion
    }
}

#[cfg(test)]
mod tests {
    //! Contract: the densities the neighbour search sums as it filters
    //! ([`lists_and_densities`], read back by the density stage) are bit
    //! for bit the sums over the same lists ([`densities`]), and its lists
    //! bit for bit [`neighbour_search::build`]'s, on random scenes (every
    //! kernel, boundary model and equation of state), 2D and 3D, f32 and
    //! f64.

    use super::*;
    use crate::{CpuSolver, Serial};
    use proptest::prelude::*;
    use sph_core::Solver;
    use sph_core::scene::Scene;
    use sph_test_support::scenes::{SceneSpace, scenes};

    fn check<T: Real, const D: usize>(scene: &Scene) -> Result<(), TestCaseError> {
        let Ok(mut s) = CpuSolver::<T, D, Serial>::new(scene, Serial) else {
            return Ok(());
        };
        for _ in 0..3 {
            if s.step().is_err() {
                return Ok(());
            }
        }
        s.neighbour_stage();
        if !s.neighbours.has_sums() {
            // The continuity density: nothing summed.
            prop_assert!(s.model.density.continuity.is_some());
            return Ok(());
        }
        s.density_stage();
        let mut grid = Grid::default();
        let mut plain = NeighbourList::default();
        let domain = s.model.domain;
        neighbour_search::build(&Serial, &domain, &s.x, s.model.h, &mut grid, &mut plain);
        prop_assert!(!plain.has_sums());
        let n = s.x.len();
        for i in 0..n {
            prop_assert_eq!(plain.of(i), s.neighbours.of(i), "particle {}'s list", i);
        }
        let mut rho = vec![T::zero(); n];
        densities(
            &s.model, &domain, &s.walls, 0, &plain, &s.x, &s.m, &s.wall, &mut rho,
        );
        let bits = |r: &[T]| bytemuck::cast_slice::<T, u8>(r).to_vec();
        prop_assert_eq!(bits(&rho), bits(&s.rho_new));
        // The scalar filter and sums (the fallback where AVX2 is missing):
        // the same lists and sums.
        let mut scalar = NeighbourList::default();
        lists_and_densities_on(
            Isa::Scalar,
            &Serial,
            &s.model,
            &domain,
            &s.x,
            &s.m,
            &mut grid,
            &mut scalar,
        );
        for i in 0..n {
            prop_assert_eq!(plain.of(i), scalar.of(i), "particle {}'s scalar list", i);
            prop_assert_eq!(
                scalar.sum::<T>(i).map(|v| v.as_f64().to_bits()),
                s.neighbours.sum::<T>(i).map(|v| v.as_f64().to_bits()),
                "particle {}'s scalar sum",
                i
            );
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn the_searchs_sums_are_the_density_stages_2d(scene in scenes::<2>(SceneSpace::smooth::<2>())) {
            check::<f32, 2>(&scene)?;
            check::<f64, 2>(&scene)?;
        }

        #[test]
        fn the_searchs_sums_are_the_density_stages_3d(scene in scenes::<3>(SceneSpace::smooth::<3>())) {
            check::<f32, 3>(&scene)?;
            check::<f64, 3>(&scene)?;
        }
    }
}
