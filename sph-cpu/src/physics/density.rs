//! Density: by summation, and the continuity equation's rate.

use super::pairs::for_each_pair;
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::kernels::{Kernel, KernelVisitor};
use sph_core::model::{Continuity, Model};
use sph_core::{Displace, Real};

/// `rho_i = sum_j m_j W(|x_i - x_j|)` over the neighbours (i itself
/// included), plus the wall's share when the boundary model has one.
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
    summed(model, disp, walls, i, neighbours, x, m, wall)
}

/// The summed density with each mass weighted by `weight` (the relaxation
/// scheme's `sum_j m_j s_j W_ij`), plus the wall's share.
#[inline]
#[allow(clippy::too_many_arguments)] // the particle state, split by field
pub fn weighted_density<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    i: usize,
    neighbours: &[u32],
    x: &[SVector<T, D>],
    m: &[T],
    weight: &[T],
    wall: Option<&WallSample<T, D>>,
) -> T {
    summed(model, disp, walls, i, neighbours, x, (m, weight), wall)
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

#[inline(always)]
#[allow(clippy::too_many_arguments)] // the particle state, split by field
fn summed<T: Real, const D: usize, P: Displace<T, D>, M: MassOf<T>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    i: usize,
    neighbours: &[u32],
    x: &[SVector<T, D>],
    m: M,
    wall: Option<&WallSample<T, D>>,
) -> T {
    let mut rho = model.density.kernel.visit(Sum {
        disp,
        i,
        neighbours,
        x,
        m,
    });
    if let Some(s) = wall {
        rho += walls.density(s);
    }
    rho
}

/// The fluid part of the sum, monomorphised per kernel.
struct Sum<'a, T: Real, const D: usize, P, M> {
    disp: P,
    i: usize,
    neighbours: &'a [u32],
    x: &'a [SVector<T, D>],
    m: M,
}

impl<T: Real, const D: usize, P: Displace<T, D>, M: MassOf<T>> KernelVisitor<T, D>
    for Sum<'_, T, D, P, M>
{
    type Output = T;
    #[inline]
    fn visit<K: Kernel<T, D>>(self, kernel: &K) -> T {
        let mut rho = T::zero();
        for_each_pair(self.disp, self.x[self.i], self.neighbours, self.x, |p| {
            rho += self.m.mass(p.j) * kernel.w(p.d2.sqrt());
        });
        rho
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
