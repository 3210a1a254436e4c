//! Saving and restoring the state between two steps, for checkpoints: the
//! internal order and every value, so that a resumed run takes bitwise the
//! steps the saving run would have taken.

use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use nalgebra::SVector;
use sph_core::{Real, SolverError, SolverState};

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
        state.check(self.x.len(), self.model.scheme.carried_fields())?;
        let values = state.values_in::<T>()?;
        self.x = values.positions;
        self.v = values.velocities;
        self.m = values.masses;
        self.rho = values.densities;
        self.p = values.pressures;
        self.carried = values.carried;
        self.id.clone_from(&state.ids);
        self.time = state.time;
        self.stats = state.stats;
        Ok(())
    }
}
