//! Density: by summation, and the continuity equation's rate.

use super::pairs::for_each_pair;
use crate::neighbour_search::NeighbourList;
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::kernels::{Kernel, KernelVisitor};
use sph_core::lanes::{Arch, BLOCK, Lanes, Scalar, Simd, WithSimd, join};
use sph_core::model::{Continuity, Model};
use sph_core::{Displace, Real};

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
        let w = l.width();
        let zero = l.splat(T::zero());
        for (k, out) in self.out.iter_mut().enumerate() {
            let i = start + k;
            let xi = x[i];
            let mut acc = [zero; BLOCK];
            let (mut d2, mut mass) = ([T::zero(); BLOCK], [T::zero(); BLOCK]);
            for block in lists(i).chunks(BLOCK) {
                for (b, &j) in block.iter().enumerate() {
                    let j = j as usize;
                    d2[b] = disp.displacement(&xi, &x[j]).norm_squared();
                    mass[b] = m.mass(j);
                }
                mass[block.len()..].fill(T::zero());
                for (v, a) in acc.iter_mut().enumerate().take(vectors) {
                    let lanes = v * w..(v + 1) * w;
                    let wij = self.kernel.w_lanes(l, l.sqrt(l.load(&d2[lanes.clone()])));
                    *a = l.add(*a, l.mul(l.load(&mass[lanes]), wij));
                }
            }
            let mut partials = [T::zero(); BLOCK];
            for (v, a) in acc.iter().enumerate().take(vectors) {
                l.store(*a, &mut partials[v * w..(v + 1) * w]);
            }
            *out = join(&partials);
        }
    }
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
