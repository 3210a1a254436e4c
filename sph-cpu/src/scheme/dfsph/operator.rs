//! DFSPH's pressure operator over the neighbour lists (Bender & Koschier
//! 2015, 2017), matrix-free.
//!
//! The unknown is each particle's stiffness `kappa_i = p_i / rho_i^2`. Its
//! pressure acceleration is
//!
//! `a_i = -(G kappa)_i = -sum_j m_j (kappa_i + kappa_j) grad W_ij - kappa_i
//! rho0 grad Gamma_i`:
//!
//! the symmetric pressure force, the density-map wall taking the
//! particle's own stiffness once (as SPlisHSPlasH's DFSPH does). The wall's
//! fluid at the particle's own pressure would count it twice (`p_i /
//! rho_i^2 + p_i / rho0^2`), which balances a uniform pressure exactly; but
//! a particle at its rest distance from a wall has a density that does not
//! change as it moves alone (the fluid's share falls as the wall's rises),
//! so its stiffness is set by its neighbours' needs, and counted twice it
//! launched the floor's particles off the wall (a settling tank gained
//! kinetic energy without bound, on every linear solver). Counted once,
//! the neighbours press a wall particle slightly into the wall until its
//! density answers; the price is the hydrostatic profile's accuracy in the
//! first support from the walls (docs/validation.md).
//!
//! The density's rate under a velocity field `u` is
//!
//! `(D u)_i = sum_j m_j (u_i - u_j) . grad W_ij + rho0 grad Gamma_i . u_i`,
//!
//! the time derivative of the summed density with its wall share. Both
//! take the density kernel's gradient. A velocity change `dt a` changes the
//! density over a step by `dt^2 D a`, so the pressure system of both solves
//! is `A kappa = b` with `A = dt^2 D G`. With `M` the masses, `D = M^-1 G^T
//! M` (exactly, for any masses, walls included): `M A = dt^2 G^T M G` is
//! symmetric positive semi-definite, which the conjugate gradient solves.
//! Its diagonal, DFSPH's factor, is `A_ii = dt^2 (|sum_j m_j grad W_ij +
//! rho0 grad Gamma_i|^2 + m_i sum_j m_j |grad W_ij|^2)`.

use crate::executor::Executor;
use crate::neighbour_search::NeighbourList;
use crate::physics::for_each_pair;
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::kernels::{Kernel, KernelVisitor};
use sph_core::model::Model;
use sph_core::{Displace, Real};

/// What the operator reads of the solver, borrowed for one stage.
pub(crate) struct Operator<'a, T: Real, const D: usize, X, P> {
    pub exec: &'a X,
    pub model: &'a Model<T, D>,
    pub walls: &'a Walls<T, D>,
    pub disp: P,
    pub x: &'a [SVector<T, D>],
    pub m: &'a [T],
    pub neighbours: &'a NeighbourList,
    pub wall: &'a [Option<WallSample<T, D>>],
}

impl<T: Real, const D: usize, X: Executor, P: Displace<T, D>> Operator<'_, T, D, X, P> {
    fn wall(&self, i: usize) -> Option<&WallSample<T, D>> {
        self.wall.get(i).and_then(Option::as_ref)
    }

    /// `rho0 grad Gamma_i` (zero away from the walls).
    fn wall_gradient(&self, i: usize) -> SVector<T, D> {
        self.wall(i)
            .map_or_else(SVector::zeros, |w| self.walls.density_gradient(w))
    }

    /// Runs `sum` over particle `i`'s neighbours (not itself) with each
    /// pair's `grad W_ij` of the density kernel.
    fn pairs<S: PairSum<T, D>>(&self, i: usize, sum: S) -> S::Output {
        self.model.density.kernel.visit(Gradients {
            disp: self.disp,
            i,
            neighbours: self.neighbours.of(i),
            x: self.x,
            sum,
        })
    }

    /// Every particle's `A_ii / dt^2`.
    pub fn diagonal(&self, out: &mut [T]) {
        let m = self.m;
        self.exec.for_chunks(out, |start, out| {
            for (k, d) in out.iter_mut().enumerate() {
                let i = start + k;
                let (sum, sum2) = self.pairs(
                    i,
                    Diagonal {
                        m,
                        sum: SVector::zeros(),
                        sum2: T::zero(),
                    },
                );
                *d = (sum + self.wall_gradient(i)).norm_squared() + m[i] * sum2;
            }
        });
    }

    /// Every particle's pressure acceleration `-(G kappa)_i`.
    pub fn accelerations(&self, kappa: &[T], out: &mut [SVector<T, D>]) {
        let m = self.m;
        self.exec.for_chunks(out, |start, out| {
            for (k, a) in out.iter_mut().enumerate() {
                let i = start + k;
                let ki = kappa[i];
                let sum = self.pairs(
                    i,
                    Accelerate {
                        m,
                        kappa,
                        ki,
                        sum: SVector::zeros(),
                    },
                );
                *a = -(sum + self.wall_gradient(i) * ki);
            }
        });
    }

    /// Every particle's density rate `(D u)_i` under velocities `u`.
    pub fn divergence(&self, u: &[SVector<T, D>], out: &mut [T]) {
        let m = self.m;
        self.exec.for_chunks(out, |start, out| {
            for (k, r) in out.iter_mut().enumerate() {
                let i = start + k;
                let ui = u[i];
                let sum = self.pairs(
                    i,
                    Divergence {
                        m,
                        u,
                        ui,
                        sum: T::zero(),
                    },
                );
                *r = sum + self.wall_gradient(i).dot(&ui);
            }
        });
    }
}

/// A sum over one particle's pairs, given each pair's `grad W_ij`.
trait PairSum<T: Real, const D: usize> {
    type Output;
    fn pair(&mut self, j: usize, grad_w: SVector<T, D>);
    fn done(self) -> Self::Output;
}

/// A pair sum monomorphised per kernel (the kernel enum is matched once
/// per particle).
struct Gradients<'a, T: Real, const D: usize, P, S> {
    disp: P,
    i: usize,
    neighbours: &'a [u32],
    x: &'a [SVector<T, D>],
    sum: S,
}

impl<T: Real, const D: usize, P: Displace<T, D>, S: PairSum<T, D>> KernelVisitor<T, D>
    for Gradients<'_, T, D, P, S>
{
    type Output = S::Output;
    #[inline]
    fn visit<K: Kernel<T, D>>(self, kernel: &K) -> S::Output {
        let Self {
            disp,
            i,
            neighbours,
            x,
            mut sum,
        } = self;
        for_each_pair(disp, x[i], neighbours, x, |p| {
            if p.j != i {
                sum.pair(p.j, p.r * kernel.grad_factor(p.d2.sqrt()));
            }
        });
        sum.done()
    }
}

/// `(sum_j m_j grad W_ij, sum_j m_j |grad W_ij|^2)`.
struct Diagonal<'a, T, const D: usize> {
    m: &'a [T],
    sum: SVector<T, D>,
    sum2: T,
}

impl<T: Real, const D: usize> PairSum<T, D> for Diagonal<'_, T, D> {
    type Output = (SVector<T, D>, T);
    #[inline(always)]
    fn pair(&mut self, j: usize, g: SVector<T, D>) {
        self.sum += g * self.m[j];
        self.sum2 += self.m[j] * g.norm_squared();
    }
    fn done(self) -> Self::Output {
        (self.sum, self.sum2)
    }
}

/// `sum_j m_j (kappa_i + kappa_j) grad W_ij`.
struct Accelerate<'a, T, const D: usize> {
    m: &'a [T],
    kappa: &'a [T],
    ki: T,
    sum: SVector<T, D>,
}

impl<T: Real, const D: usize> PairSum<T, D> for Accelerate<'_, T, D> {
    type Output = SVector<T, D>;
    #[inline(always)]
    fn pair(&mut self, j: usize, g: SVector<T, D>) {
        self.sum += g * (self.m[j] * (self.ki + self.kappa[j]));
    }
    fn done(self) -> Self::Output {
        self.sum
    }
}

/// `sum_j m_j (u_i - u_j) . grad W_ij`.
struct Divergence<'a, T, const D: usize> {
    m: &'a [T],
    u: &'a [SVector<T, D>],
    ui: SVector<T, D>,
    sum: T,
}

impl<T: Real, const D: usize> PairSum<T, D> for Divergence<'_, T, D> {
    type Output = T;
    #[inline(always)]
    fn pair(&mut self, j: usize, g: SVector<T, D>) {
        self.sum += self.m[j] * (self.ui - self.u[j]).dot(&g);
    }
    fn done(self) -> Self::Output {
        self.sum
    }
}
