//! Saving and restoring the state between two steps, for checkpoints: the
//! internal order and every value, so that a resumed run takes bitwise the
//! steps the saving run would have taken.

use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use nalgebra::SVector;
use sph_core::{ParameterError, Real, SolverError, SolverState};

impl<T: Real, const D: usize, X: Executor> CpuSolver<T, D, X> {
    /// The state in internal order, every value widened to `f64` (exact).
    pub(crate) fn save(&self) -> SolverState<D> {
        let wide = |v: &[T]| v.iter().map(|x| x.as_f64()).collect::<Vec<_>>();
        let wide_vec = |v: &[SVector<T, D>]| v.iter().map(|x| x.map(Real::as_f64)).collect();
        SolverState {
            time: self.time,
            stats: self.stats,
            ids: self.id.clone(),
            positions: wide_vec(&self.x),
            velocities: wide_vec(&self.v),
            masses: wide(&self.m),
            densities: wide(&self.rho),
            pressures: wide(&self.p),
            carried: wide(&self.carried),
        }
    }

    /// Takes `state` as its own, after checking that it fits this solver
    /// and that every value is one of `T` (a state saved in `f64` does not
    /// resume an `f32` solver: its steps would not be the ones saved).
    pub(crate) fn restore(&mut self, state: &SolverState<D>) -> Result<(), SolverError> {
        state.check(self.x.len(), !self.carried.is_empty())?;
        let narrow = |v: &[f64]| -> Option<Vec<T>> {
            v.iter()
                .map(|&x| {
                    let t = T::of(x);
                    (t.as_f64().to_bits() == x.to_bits()).then_some(t)
                })
                .collect()
        };
        let narrow_vec = |v: &[SVector<f64, D>]| -> Option<Vec<SVector<T, D>>> {
            v.iter()
                .map(|x| {
                    let t = x.map(T::of);
                    (t.map(Real::as_f64) == *x).then_some(t)
                })
                .collect()
        };
        let not_exact = || {
            SolverError::Parameter(ParameterError::plain(
                "state",
                &format!(
                    "holds values that are not {} numbers: it was saved by a solver of another precision",
                    T::NAME
                ),
            ))
        };
        let (x, v) = (
            narrow_vec(&state.positions).ok_or_else(not_exact)?,
            narrow_vec(&state.velocities).ok_or_else(not_exact)?,
        );
        let m = narrow(&state.masses).ok_or_else(not_exact)?;
        let rho = narrow(&state.densities).ok_or_else(not_exact)?;
        let p = narrow(&state.pressures).ok_or_else(not_exact)?;
        let carried = narrow(&state.carried).ok_or_else(not_exact)?;
        (self.x, self.v, self.m, self.rho, self.p, self.carried) = (x, v, m, rho, p, carried);
        self.id.clone_from(&state.ids);
        self.time = state.time;
        self.stats = state.stats;
        Ok(())
    }
}
