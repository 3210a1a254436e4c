//! DFSPH's pressure operator over the neighbour lists (Bender & Koschier
//! 2015, 2017), matrix-free.
//!
//! The unknown is each particle's stiffness `kappa_i = p_i / rho_i^2`. Its
//! pressure acceleration is
//!
//! `a_i = -(G kappa)_i = -sum_j m_j (kappa_i + kappa_j) grad W_ij - 2
//! kappa_i rho0 grad Gamma_i`,
//!
//! and the density's rate under a velocity field `u`, as the solves see
//! it, is
//!
//! `(D u)_i = sum_j m_j (u_i - u_j) . grad W_ij + 2 rho0 grad Gamma_i . u_i`.
//!
//! The density-map wall is the particle's mirror image ([`WALL_MIRROR`]):
//! the wall's fluid at the particle's pressure (as the wcsph walls take it,
//! `p_i / rho_i^2 + p_i / rho0^2`, to first order in `rho_i / rho0 - 1`)
//! and moving as the particle's reflection, so that approaching the wall
//! closes the gap at twice the particle's normal speed. Both terms count
//! the wall twice, and so `D = M^-1 G^T M` holds (`M` the masses, exactly,
//! for any masses): `M A = dt^2 G^T M G` stays symmetric positive
//! semi-definite, which the conjugate gradient solves. With the walls'
//! hydrostatic term in the non-pressure forces, a column at the exact
//! hydrostatic pressure is in balance at a wall.
//!
//! The wall taken once in both (SPlisHSPlasH's DFSPH) is symmetric too but
//! does not balance a uniform pressure: the neighbours pressed each wall
//! particle into the wall with `kappa_i rho0 grad Gamma_i` (the settled
//! tank's floor row at 1 to 3 mm of the wall instead of 5, held there by
//! the guard, its pressure 2.4 times hydrostatic, L2 error 52 %); twice in
//! the force alone (not symmetric) launched the floor's particles off the
//! wall whenever the solve stopped short of convergence. Twice in both: the
//! floor row at its rest distance, its pressure 0.96 to 1.0 times
//! hydrostatic, L2 error 7 to 13 % (docs/validation.md).
//!
//! The solves' system is `A kappa = b` with `A = dt^2 D G`: a velocity
//! change `dt a` changes the density over a step by `dt^2 D a`. The summed
//! density, which the density solve's source starts from, has the wall's
//! share once (`rho0 Gamma_i`); at rest, where the solves find `D v = 0`
//! and `rho = rho0`, the mirror's doubled rate is zero too. Both take the
//! density kernel's gradient. The diagonal of `A`, DFSPH's factor, is `A_ii
//! = dt^2 (|sum_j m_j grad W_ij + 2 rho0 grad Gamma_i|^2 + m_i sum_j m_j
//! |grad W_ij|^2)`.
//!
//! The particles do not move within a step's solves, so each pair's
//! `m_j grad W_ij` is evaluated once per step ([`density_and_factors`], in the
//! pass that sums the density) and every product with `A` reads it back in neighbour
//! order (half the dam break's stepping time against evaluating the
//! kernel in place; the mass inside saves a gather and a product per pair
//! on each of the iteration's two passes). Each particle's own share of
//! both sums, `kappa_i S_i` and `u_i . S_i` with `S_i = sum_j m_j grad
//! W_ij + 2 rho0 grad Gamma_i` (its total gradient, [`density_and_factors`]
//! stores it), is taken once per particle, so that a pair costs one
//! gather and one product: `(G kappa)_i = kappa_i S_i + sum_j kappa_j m_j
//! grad W_ij`, `(D u)_i = u_i . S_i - sum_j u_j . m_j grad W_ij`. The
//! particle's own entry in its list has a zero gradient and adds nothing.

use crate::executor::{CHUNK, Executor};
use crate::neighbour_search::NeighbourList;
use crate::physics::for_each_pair;
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::kernels::{Kernel, KernelVisitor};
use sph_core::lanes::{BLOCK, join};
use sph_core::model::Model;
use sph_core::{Displace, Real};

/// How many times the density-map wall counts in the solves' force and
/// density rate: the wall's fluid mirrors the particle, its pressure and
/// its motion (see the module's documentation).
pub const WALL_MIRROR: f64 = 2.0;

/// What the operator reads of the solver, borrowed for one stage.
pub(crate) struct Operator<'a, T: Real, const D: usize, X> {
    pub exec: &'a X,
    pub m: &'a [T],
    pub neighbours: &'a NeighbourList,
    /// Each pair's `m_j grad W_ij`, per chunk of [`CHUNK`] particles in
    /// neighbour-list order ([`density_and_factors`]): the positions do not
    /// move within a step's solves, so the kernel is evaluated once per
    /// step instead of twice per iteration.
    pub grads: &'a [Vec<SVector<T, D>>],
    /// Each particle's total gradient `S_i = sum_j m_j grad W_ij + 2 rho0
    /// grad Gamma_i`, from [`density_and_factors`].
    pub total: &'a [SVector<T, D>],
}

/// The step's pass over the pairs, before the solves: each particle's
/// summed density into `rho` (the fluid's share and the density-map wall's
/// once, as [`crate::physics::densities`] sums it, in the lane sum's
/// order), every pair's `m_j grad
/// W_ij` of the density kernel into `grads` (zero for the particle itself;
/// per chunk of [`CHUNK`] particles, in neighbour-list order), each
/// particle's total gradient `S_i = sum_j m_j grad W_ij + 2 rho0 grad
/// Gamma_i` into `total` and its `A_ii / dt^2 = |S_i|^2 + m_i sum_j m_j
/// |grad W_ij|^2` into `diag`.
///
/// One walk over each particle's neighbours serves all four: the pair's
/// displacement, distance and square root are taken once, where the
/// summed density, the gradient cache and the diagonal each took them
/// (or read the cache back) in a pass of their own. The sums run in the
/// same order as those passes did, so every value is bitwise the same.
#[allow(clippy::too_many_arguments)] // the particle state, split by field
pub(crate) fn density_and_factors<T: Real, const D: usize, X: Executor, P: Displace<T, D>>(
    exec: &X,
    model: &Model<T, D>,
    walls: &Walls<T, D>,
    disp: P,
    x: &[SVector<T, D>],
    m: &[T],
    neighbours: &NeighbourList,
    wall: &[Option<WallSample<T, D>>],
    out: FactorsOut<'_, T, D>,
) {
    let n = x.len();
    let FactorsOut {
        rho,
        grads,
        total,
        diag,
    } = out;
    grads.resize_with(n.div_ceil(CHUNK), Vec::new);
    let mut chunks: Vec<ChunkOut<'_, T, D>> = grads
        .iter_mut()
        .zip(rho.chunks_mut(CHUNK))
        .zip(total.chunks_mut(CHUNK))
        .zip(diag.chunks_mut(CHUNK))
        .map(|(((grads, rho), total), diag)| ChunkOut {
            grads,
            rho,
            total,
            diag,
        })
        .collect();
    exec.for_each(&mut chunks, |c, chunk| {
        chunk.grads.clear();
        model.density.kernel.visit(FillChunk {
            disp,
            start: c * CHUNK,
            walls,
            neighbours,
            wall,
            x,
            m,
            out: chunk,
        });
    });
}

/// Where [`density_and_factors`] writes: whole arrays of `n`.
pub(crate) struct FactorsOut<'a, T, const D: usize> {
    pub rho: &'a mut [T],
    pub grads: &'a mut Vec<Vec<SVector<T, D>>>,
    pub total: &'a mut [SVector<T, D>],
    pub diag: &'a mut [T],
}

/// One chunk's share of [`FactorsOut`].
struct ChunkOut<'a, T, const D: usize> {
    grads: &'a mut Vec<SVector<T, D>>,
    rho: &'a mut [T],
    total: &'a mut [SVector<T, D>],
    diag: &'a mut [T],
}

/// Fills one chunk, monomorphised per kernel.
struct FillChunk<'a, 'o, T: Real, const D: usize, P> {
    disp: P,
    start: usize,
    walls: &'a Walls<T, D>,
    neighbours: &'a NeighbourList,
    wall: &'a [Option<WallSample<T, D>>],
    x: &'a [SVector<T, D>],
    m: &'a [T],
    out: &'o mut ChunkOut<'a, T, D>,
}

impl<T: Real, const D: usize, P: Displace<T, D>> KernelVisitor<T, D>
    for FillChunk<'_, '_, T, D, P>
{
    type Output = ();
    fn visit<K: Kernel<T, D>>(self, kernel: &K) {
        let (m, out) = (self.m, self.out);
        for k in 0..out.rho.len() {
            let i = self.start + k;
            let (mut sum, mut sum2) = (SVector::zeros(), T::zero());
            // The density in the lane sum's order (`sph_core::lanes`), so
            // that it is the density stage's bitwise.
            let (mut partials, mut b) = ([T::zero(); BLOCK], 0);
            for_each_pair(self.disp, self.x[i], self.neighbours.of(i), self.x, |p| {
                let d = p.d2.sqrt();
                partials[b] += m[p.j] * kernel.w(d);
                b = (b + 1) % BLOCK;
                let g = if p.j == i {
                    SVector::zeros()
                } else {
                    p.r * (kernel.grad_factor(d) * m[p.j])
                };
                out.grads.push(g);
                sum += g;
                sum2 += g.norm_squared() / m[p.j];
            });
            let mut rho = join(&partials);
            let w = self.wall.get(i).and_then(Option::as_ref);
            if let Some(w) = w {
                rho += self.walls.density(w);
            }
            let wall_gradient = w.map_or_else(SVector::zeros, |w| {
                self.walls.density_gradient(w) * T::of(WALL_MIRROR)
            });
            out.rho[k] = rho;
            out.total[k] = sum + wall_gradient;
            out.diag[k] = out.total[k].norm_squared() + m[i] * sum2;
        }
    }
}

impl<T: Real, const D: usize, X: Executor> Operator<'_, T, D, X> {
    /// Runs `sum` over particle `i`'s neighbours `nb` with each pair's `m_j
    /// grad W_ij` from `grads`, `i`'s slice of its chunk's cache (the
    /// particle's own entry is zero: [`density_and_factors`]).
    #[inline]
    fn pairs<S: PairSum<T, D>>(nb: &[u32], grads: &[SVector<T, D>], mut sum: S) -> S::Output {
        for (&j, g) in nb.iter().zip(grads) {
            sum.pair(j as usize, *g);
        }
        sum.done()
    }

    /// Calls `f(i, nb_i, grads_i, out_i)` for every particle, chunk by
    /// chunk, with `nb_i` its neighbours and `grads_i` their cached
    /// gradients.
    fn each<A: Send>(
        &self,
        out: &mut [A],
        f: impl Fn(usize, &[u32], &[SVector<T, D>], &mut A) + Sync + Send,
    ) {
        self.exec.for_chunks(out, |start, out| {
            let buf = &self.grads[start / CHUNK];
            let mut at = 0;
            for (k, o) in out.iter_mut().enumerate() {
                let i = start + k;
                let nb = self.neighbours.of(i);
                f(i, nb, &buf[at..at + nb.len()], o);
                at += nb.len();
            }
        });
    }

    /// Every particle's pressure acceleration `-(G kappa)_i`.
    pub fn accelerations(&self, kappa: &[T], out: &mut [SVector<T, D>]) {
        let total = self.total;
        self.each(out, |i, nb, grads, a| {
            let sum = Self::pairs(
                nb,
                grads,
                Accelerate {
                    kappa,
                    sum: SVector::zeros(),
                },
            );
            *a = -(total[i] * kappa[i] + sum);
        });
    }

    /// Every particle's density rate `(D u)_i` under velocities `u`.
    pub fn divergence(&self, u: &[SVector<T, D>], out: &mut [T]) {
        self.each(out, |i, nb, grads, r| {
            *r = self.divergence_of(i, nb, grads, u)
        });
    }

    /// Every particle's `b_i + scale (D u)_i`: a residual in one pass.
    pub fn affine_divergence(&self, u: &[SVector<T, D>], b: &[T], scale: T, out: &mut [T]) {
        self.each(out, |i, nb, grads, r| {
            *r = b[i] + scale * self.divergence_of(i, nb, grads, u);
        });
    }

    #[inline(always)]
    fn divergence_of(
        &self,
        i: usize,
        nb: &[u32],
        grads: &[SVector<T, D>],
        u: &[SVector<T, D>],
    ) -> T {
        let sum = Self::pairs(nb, grads, Divergence { u, sum: T::zero() });
        self.total[i].dot(&u[i]) - sum
    }
}

/// A sum over one particle's pairs, given each pair's `grad W_ij`.
trait PairSum<T: Real, const D: usize> {
    type Output;
    fn pair(&mut self, j: usize, grad_w: SVector<T, D>);
    fn done(self) -> Self::Output;
}

/// `sum_j kappa_j m_j grad W_ij`.
struct Accelerate<'a, T, const D: usize> {
    kappa: &'a [T],
    sum: SVector<T, D>,
}

impl<T: Real, const D: usize> PairSum<T, D> for Accelerate<'_, T, D> {
    type Output = SVector<T, D>;
    #[inline(always)]
    fn pair(&mut self, j: usize, g: SVector<T, D>) {
        self.sum += g * self.kappa[j];
    }
    fn done(self) -> Self::Output {
        self.sum
    }
}

/// `sum_j u_j . m_j grad W_ij`.
struct Divergence<'a, T, const D: usize> {
    u: &'a [SVector<T, D>],
    sum: T,
}

impl<T: Real, const D: usize> PairSum<T, D> for Divergence<'_, T, D> {
    type Output = T;
    #[inline(always)]
    fn pair(&mut self, j: usize, g: SVector<T, D>) {
        self.sum += self.u[j].dot(&g);
    }
    fn done(self) -> Self::Output {
        self.sum
    }
}
