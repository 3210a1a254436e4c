//! DFSPH's solves by faer's matrix-free Krylov solvers: BiCGSTAB and the
//! conjugate gradient, preconditioned by the system's diagonal (Jacobi).
//!
//! The pressure operator ([`Operator`]) is a faer [`LinOp`] over the
//! neighbour lists; no matrix is assembled. The complementarity `kappa >=
//! 0` becomes a primal active-set method: the particles that carry
//! pressure (a positive warm stiffness, or compression left) are solved
//! for with the others held at zero (their rows the identity, scaled to the
//! diagonal), then stiffnesses that came out negative leave the set and
//! particles still compressed join it, until the set holds or the
//! iterations run out. A pass whose projection raised the error is kept
//! (the next starts from the smaller set it left), and the solve returns
//! the passes' lowest-error stiffnesses. Each pass stops where its
//! residual's 2-norm has fallen as far as the solve's error must
//! ([`pass_tolerance`]). Every system is `S kappa = M b`, `S = M A` (`M` the
//! masses: symmetric positive semi-definite, see [`operator`](super::operator)),
//! restricted to the active set.
//!
//! The Krylov vectors are `f64` in both precisions; each application of
//! the operator computes in the solver's precision `T` through its
//! executor, in fixed chunk order, so serial and rayon runs agree
//! bitwise. faer runs its vector operations sequentially (`Par::Seq`):
//! they are O(n) beside the operator's O(n neighbours), and faer's
//! parallel reductions would split sums by thread count.

use super::operator::Operator;
use super::{
    Solve, apply, check_diverged, operator_of, report_slot, settings, solve_error, sweep,
    tolerance, watch_growth,
};
use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::bicgstab::{BicgParams, bicgstab, bicgstab_scratch};
use faer::matrix_free::conjugate_gradient::{
    CgParams, conjugate_gradient, conjugate_gradient_scratch,
};
use faer::matrix_free::{IdentityPrecond, InitialGuessStatus, LinOp, Precond};
use faer::{Mat, MatMut, MatRef, Par};
use nalgebra::SVector;
use sph_core::scene::LinearSolver;
use sph_core::{Real, SolverError};
use std::fmt;
use std::sync::Mutex;

/// Active-set passes at most per solve.
const MAX_PASSES: u32 = 16;

/// `S` restricted to the active set: `y_i = m_i (A x)_i` on active rows,
/// `y_i = m_i A_ii x_i` on the others (which the right-hand side holds at
/// zero), with `x` zero off the set before `A` is applied.
struct System<'a, T: Real, const D: usize, X> {
    op: Operator<'a, T, D, X>,
    dt2: T,
    /// `m_i A_ii`, floored at a tiny positive value.
    scaled_diag: &'a [f64],
    active: &'a [bool],
    /// The products' work arrays, kept across the solve's products (faer
    /// applies the operator through `&self`).
    scratch: &'a Mutex<Scratch<T, D>>,
}

/// What the latest Krylov solve did beyond its iterations (for the
/// stage's work model): the products with the operator inside faer's
/// passes, the active-set passes (each closed by an apply of the
/// projected stiffnesses), and whether the best pass's stiffnesses were
/// restored (one more apply).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct KrylovCounts {
    /// Products with the operator inside the passes.
    pub products: u64,
    /// Active-set passes.
    pub passes: u32,
    /// Whether the lowest-error pass was restored at the end.
    pub restored: bool,
}

/// The arrays one product with the operator works in, and the products
/// taken (for the stage's work model).
#[derive(Debug, Default)]
pub(super) struct Scratch<T, const D: usize> {
    kappa: Vec<T>,
    ap: Vec<SVector<T, D>>,
    div: Vec<T>,
    /// Products with the operator since the scratch was made.
    pub products: u64,
}

impl<T: Real, const D: usize, X> fmt::Debug for System<'_, T, D, X> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "DFSPH pressure system ({} unknowns)", self.active.len())
    }
}

impl<T: Real, const D: usize, X: Executor> LinOp<f64> for System<'_, T, D, X> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }

    fn nrows(&self) -> usize {
        self.active.len()
    }

    fn ncols(&self) -> usize {
        self.active.len()
    }

    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _: &mut MemStack) {
        let mut out = out;
        let n = self.active.len();
        // A poisoned lock only means a product panicked; its arrays are
        // overwritten whole below.
        let mut guard = self
            .scratch
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let Scratch {
            kappa,
            ap,
            div,
            products,
        } = &mut *guard;
        kappa.resize(n, T::zero());
        ap.resize(n, SVector::zeros());
        div.resize(n, T::zero());
        for c in 0..rhs.ncols() {
            for (i, k) in kappa.iter_mut().enumerate() {
                *k = if self.active[i] {
                    T::of(rhs[(i, c)])
                } else {
                    T::zero()
                };
            }
            self.op.accelerations(kappa, ap);
            self.op.divergence(ap, div);
            *products += 1;
            for i in 0..n {
                out[(i, c)] = if self.active[i] {
                    // (A kappa)_i = -dt^2 (D ap)_i.
                    -(self.dt2 * div[i]).as_f64() * self.op.m[i].as_f64()
                } else {
                    self.scaled_diag[i] * rhs[(i, c)]
                };
            }
        }
    }

    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, s: &mut MemStack) {
        self.apply(out, rhs, par, s);
    }
}

/// The Jacobi preconditioner: `1 / S_ii`.
#[derive(Debug)]
struct Jacobi<'a> {
    scaled_diag: &'a [f64],
}

impl LinOp<f64> for Jacobi<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }

    fn nrows(&self) -> usize {
        self.scaled_diag.len()
    }

    fn ncols(&self) -> usize {
        self.scaled_diag.len()
    }

    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, s: &mut MemStack) {
        let mut out = out;
        out.copy_from(rhs);
        self.apply_in_place(out, par, s);
    }

    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, s: &mut MemStack) {
        self.apply(out, rhs, par, s);
    }
}

impl Precond<f64> for Jacobi<'_> {
    fn apply_in_place_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }

    fn apply_in_place(&self, rhs: MatMut<'_, f64>, _par: Par, _: &mut MemStack) {
        let mut rhs = rhs;
        for c in 0..rhs.ncols() {
            for (i, d) in self.scaled_diag.iter().enumerate() {
                rhs[(i, c)] /= d;
            }
        }
    }

    fn conj_apply_in_place(&self, rhs: MatMut<'_, f64>, par: Par, s: &mut MemStack) {
        self.apply_in_place(rhs, par, s);
    }
}

/// Stage: the solve under way by the scene's Krylov solver, from the
/// start [`start`](super::start) left (stiffnesses and residual).
pub(super) fn solve_stage<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let cfg = settings(&s.model);
    let which: Solve = s.dfsph.solve;
    let tol = tolerance(&cfg, which);
    let n = s.x.len();
    let dt2 = s.current.dt * s.current.dt;
    let scaled_diag: Vec<f64> = (0..n)
        .map(|i| {
            let d = (s.m[i] * s.dfsph.diag[i] * dt2).as_f64();
            if d > f64::MIN_POSITIVE { d } else { 1.0 }
        })
        .collect();
    // The set: the particles that carry pressure or are compressed; with
    // tension, every particle with a diagonal (a linear system, no
    // projection).
    let tension = cfg.tension;
    let mut active: Vec<bool> = (0..n)
        .map(|i| {
            s.dfsph.diag[i] > T::zero()
                && (tension || s.dfsph.kappa[i] > T::zero() || s.dfsph.r[i] > T::zero())
        })
        .collect();
    let slot = report_slot(which);
    let mut iterations = 0u32;
    let mut error = s.current.residual;
    // The lowest error yet and its stiffnesses (the start's, at worst).
    let mut best = (error, s.dfsph.kappa.clone());
    let scratch = Mutex::new(Scratch::default());
    let mut passes = 0u32;
    for _ in 0..MAX_PASSES {
        if error <= tol || iterations >= cfg.max_iterations {
            break;
        }
        let budget = (cfg.max_iterations - iterations) as usize;
        let stop = pass_tolerance(s, &active, error, tol);
        let x = krylov_pass(s, &cfg, &active, &scaled_diag, stop, budget, &scratch);
        passes += 1;
        iterations += u32::try_from(x.1.max(1)).unwrap_or(u32::MAX);
        // Project onto kappa >= 0 (the negative leave the set) and take
        // the residual in T.
        let mut changed = false;
        for ((a, kappa), &x) in active.iter_mut().zip(&mut s.dfsph.kappa).zip(&x.0) {
            let k = if *a { x } else { 0.0 };
            if tension {
                *kappa = T::of(k);
                continue;
            }
            if *a && k <= 0.0 {
                *a = false;
                changed = true;
            }
            // A non-finite iterate stays so: the residual then reports the
            // solve as diverged.
            *kappa = if !k.is_finite() || k > 0.0 {
                T::of(k)
            } else {
                T::zero()
            };
        }
        apply(s);
        error = solve_error(s);
        check_diverged(s, error)?;
        if error < best.0 {
            best = (error, s.dfsph.kappa.clone());
        }
        // The particles still compressed join the set. A projection that
        // raised the error is not undone: the next pass starts from the
        // smaller set, which is what the projection learned.
        for (i, a) in active.iter_mut().enumerate() {
            if !*a && s.dfsph.r[i] > T::zero() && s.dfsph.diag[i] > T::zero() {
                *a = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let restored = best.0 < error;
    if restored {
        s.dfsph.kappa = best.1;
        apply(s);
        error = best.0;
    }
    s.dfsph.krylov = KrylovCounts {
        products: scratch
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .products,
        passes,
        restored,
    };
    s.current.residual = error;
    if error < s.dfsph.best_error {
        super::keep_best(s, error);
    }
    // Where the active set did not settle: projected Jacobi sweeps.
    s.dfsph.previous = error;
    s.dfsph.rises = 0;
    while error > tol && iterations < cfg.max_iterations {
        sweep(s, 1.0);
        apply(s);
        error = super::guard(s, solve_error(s));
        watch_growth(s, error);
        check_diverged(s, error)?;
        iterations += 1;
        s.dfsph.reports[slot].jacobi_sweeps += 1;
    }
    s.current.residual = error;
    s.dfsph.reports[slot].iterations = iterations;
    s.dfsph.reports[slot].error = error;
    Ok(())
}

/// Where a Krylov pass stops: faer's solvers stop on the 2-norm of the
/// system's residual, `|M r|_2` over the set, and the solve on its natural
/// residual, `error` (a mean over every particle, [`solve_error`]). The
/// pass stops where the 2-norm has fallen by the factor the error must
/// fall to half the tolerance, `|M r|_2 tol / (2 error)`, the other half
/// left to the projection's changes; the passes that follow go on where
/// the shape of the residual kept the error above the tolerance.
///
/// A fixed bound from the tolerance (`mean |r_i| <= |M r|_2 / (m_min
/// sqrt(n))`, used before) is exact only where every particle is
/// compressed alike; the dam break's compression lies in a part of its
/// particles, and the passes went far beyond the tolerance. On the
/// 12,800-particle dam break's first 0.1 s (rayon f64) this stop took the
/// conjugate gradient from 41.7 iterations a step to 33.1 and BiCGSTAB
/// from 17.2 to 9.6; keeping the passes whose projection raised the error
/// (instead of undoing them and finishing with Jacobi sweeps) took them to
/// 13.9 and 5.6, against Jacobi's 9.3 (BENCHMARKS.md).
fn pass_tolerance<T: Real, const D: usize, X: Executor>(
    s: &CpuSolver<T, D, X>,
    active: &[bool],
    error: f64,
    tol: f64,
) -> f64 {
    let norm2: f64 = (0..active.len())
        .filter(|&i| active[i])
        .map(|i| (s.m[i] * s.dfsph.r[i]).as_f64().powi(2))
        .sum();
    norm2.sqrt() * 0.5 * tol / error
}

/// One Krylov solve of the system restricted to `active`, from the
/// current stiffnesses: the iterate and the iterations taken.
fn krylov_pass<T: Real, const D: usize, X: Executor>(
    s: &CpuSolver<T, D, X>,
    cfg: &sph_core::model::Dfsph,
    active: &[bool],
    scaled_diag: &[f64],
    abs_tolerance: f64,
    budget: usize,
    scratch: &Mutex<Scratch<T, D>>,
) -> (Vec<f64>, usize) {
    let n = s.x.len();
    let mut x = Mat::<f64>::from_fn(n, 1, |i, _| {
        if active[i] {
            s.dfsph.kappa[i].as_f64()
        } else {
            0.0
        }
    });
    let b = Mat::<f64>::from_fn(n, 1, |i, _| {
        if active[i] {
            s.m[i].as_f64() * s.dfsph.source[i].as_f64()
        } else {
            0.0
        }
    });
    let system = System {
        op: operator_of!(s),
        dt2: s.current.dt * s.current.dt,
        scaled_diag,
        active,
        scratch,
    };
    let precond = Jacobi { scaled_diag };
    let par = Par::Seq;
    let taken = match cfg.linear_solver {
        LinearSolver::ConjugateGradient => {
            let params = CgParams {
                initial_guess: InitialGuessStatus::MaybeNonZero,
                abs_tolerance,
                rel_tolerance: 0.0,
                max_iters: budget,
                ..CgParams::default()
            };
            let mut mem = MemBuffer::new(conjugate_gradient_scratch(&precond, &system, 1, par));
            let result = conjugate_gradient(
                x.as_mut(),
                &precond,
                &system,
                b.as_ref(),
                params,
                |_| {},
                par,
                MemStack::new(&mut mem),
            );
            // A solve stopped by its budget still leaves its iterate.
            result.map_or(budget, |info| info.iter_count)
        }
        _ => {
            let params = BicgParams {
                initial_guess: InitialGuessStatus::MaybeNonZero,
                abs_tolerance,
                rel_tolerance: 0.0,
                max_iters: budget,
                ..BicgParams::default()
            };
            let identity = IdentityPrecond { dim: n };
            let mut mem = MemBuffer::new(bicgstab_scratch(&precond, identity, &system, 1, par));
            let result = bicgstab(
                x.as_mut(),
                &precond,
                identity,
                &system,
                b.as_ref(),
                params,
                |_| {},
                par,
                MemStack::new(&mut mem),
            );
            result.map_or(budget, |info| info.iter_count)
        }
    };
    ((0..n).map(|i| x[(i, 0)]).collect(), taken)
}
