//! The trait every backend implements.

use crate::probes::ProbeReading;
use crate::{Snapshot, SolverError, SolverState, StepStats};

/// An SPH solver for one scene, in dimension `D`. Object safe: a
/// `Box<dyn Solver<2>>` can hold any backend.
///
/// Contract: a solver built from a scene computes exactly the terms that
/// scene enables; `step` either advances the state by one time step or
/// returns an error and leaves the last good state readable through
/// `snapshot`; `snapshot` is in original particle order.
///
/// # Example
/// A toy backend (ballistic particles, no SPH) shows the shape of the trait:
/// ```
/// use nalgebra::Vector2;
/// use sph_core::{Snapshot, Solver, SolverError, StepStats};
///
/// struct Ballistic { snap: Snapshot<2>, dt: f64 }
///
/// impl Solver<2> for Ballistic {
///     fn step(&mut self) -> Result<StepStats, SolverError> {
///         for (x, v) in self.snap.positions.iter_mut().zip(&mut self.snap.velocities) {
///             v.y -= 9.81 * self.dt;
///             *x += *v * self.dt;
///         }
///         self.snap.time += self.dt;
///         self.snap.step += 1;
///         Ok(self.stats())
///     }
///     fn time(&self) -> f64 { self.snap.time }
///     fn len(&self) -> usize { self.snap.len() }
///     fn snapshot(&self) -> Result<Snapshot<2>, SolverError> { Ok(self.snap.clone()) }
///     fn stats(&self) -> StepStats {
///         StepStats { step: self.snap.step, time: self.snap.time, dt: self.dt, ..StepStats::default() }
///     }
///     fn backend(&self) -> &'static str { "ballistic" }
/// }
///
/// let snap = Snapshot {
///     ids: vec![0], positions: vec![Vector2::zeros()], velocities: vec![Vector2::zeros()],
///     densities: vec![1.0], pressures: vec![0.0], ..Snapshot::default()
/// };
/// let mut solver: Box<dyn Solver<2>> = Box::new(Ballistic { snap, dt: 0.01 });
/// solver.advance_to(0.1).unwrap();
/// assert!((solver.time() - 0.1).abs() < 1e-9);
/// assert!(solver.snapshot().unwrap().positions[0].y < 0.0);
/// ```
pub trait Solver<const D: usize>: Send {
    /// Advances by one time step.
    fn step(&mut self) -> Result<StepStats, SolverError>;

    /// Takes one step of at most `max_dt`, to land on an output or end time.
    /// This default, for backends that cannot shorten a step, takes a
    /// normal one.
    fn step_at_most(&mut self, max_dt: f64) -> Result<StepStats, SolverError> {
        let _ = max_dt;
        self.step()
    }

    /// Steps until the simulated time reaches `t` (within a millionth of a
    /// step). Backends may shorten the last step to land on `t`; this
    /// default takes whole steps.
    fn advance_to(&mut self, t: f64) -> Result<StepStats, SolverError> {
        let mut stats = self.stats();
        while self.time() < t - 1e-6 * stats.dt.max(f64::MIN_POSITIVE) {
            stats = self.step()?;
        }
        Ok(stats)
    }

    /// Takes up to `steps` steps, stopping where the simulated time reaches
    /// `until` (the last step shortened to land on it); returns the
    /// statistics of the last step. An error leaves the last good state, as
    /// `step` does. Backends that pay per step for talking to a device (the
    /// GPU) run the steps in batches with one readback each; this default
    /// steps one at a time.
    fn steps(&mut self, steps: u64, until: Option<f64>) -> Result<StepStats, SolverError> {
        let mut stats = self.stats();
        for _ in 0..steps {
            stats = match until {
                Some(t) => {
                    if self.time() >= t - 1e-6 * stats.dt.max(f64::MIN_POSITIVE) {
                        break;
                    }
                    self.step_at_most(t - self.time())?
                }
                None => self.step()?,
            };
        }
        Ok(stats)
    }

    /// Simulated time.
    fn time(&self) -> f64;

    /// Number of particles.
    fn len(&self) -> usize;

    /// Whether the solver holds no particles.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The state, in original particle order (a device readback on the GPU).
    fn snapshot(&self) -> Result<Snapshot<D>, SolverError>;

    /// Statistics of the latest step.
    fn stats(&self) -> StepStats;

    /// The backend's name: `"serial"`, `"rayon"`, `"gpu"`.
    fn backend(&self) -> &'static str;

    /// The wall time each stage of the solver's scheme has taken since it
    /// was built, in the scheme's order ([`crate::stage_time_between`]
    /// gives the time between two readings). The CPU backends time every
    /// stage; the default, for backends that do not (the GPU's stages run
    /// inside one submission), is empty.
    fn stage_times(&self) -> Vec<crate::StageTime> {
        Vec::new()
    }

    /// Samples the scene's probes (`[[probe]]`, [`crate::probes`]) in the
    /// current state: one reading per probe, in the scene's order; empty for
    /// a scene without any. The GPU evaluates them on the device and reads
    /// back only their sums. The default, for backends without probes, is
    /// `Unsupported`.
    fn probe(&mut self) -> Result<Vec<ProbeReading>, SolverError> {
        Err(SolverError::Unsupported(format!(
            "probes on the {} backend",
            self.backend()
        )))
    }

    /// The state to resume from ([`SolverState`]), between two steps. The
    /// default, for backends that cannot resume, is `Unsupported`.
    fn save_state(&self) -> Result<SolverState<D>, SolverError> {
        Err(SolverError::Unsupported(format!(
            "saving the state of the {} backend",
            self.backend()
        )))
    }

    /// Replaces the state by one that [`save_state`](Self::save_state) of a
    /// solver built from the same scene returned: the next step is then the
    /// one the saving solver would have taken (bitwise on the CPU). A state
    /// that does not fit (another particle count, ids that are not a
    /// permutation, values that are not finite) is a `Parameter` error and
    /// leaves the solver as it was.
    fn restore_state(&mut self, state: &SolverState<D>) -> Result<(), SolverError> {
        let _ = state;
        Err(SolverError::Unsupported(format!(
            "restoring the state of the {} backend",
            self.backend()
        )))
    }
}
