//! The CPU solver: state, construction and the `Solver` trait.

use crate::executor::Executor;
use crate::neighbour_search::{Grid, NeighbourList};
use crate::physics::Shift;
use crate::scheme::dfsph::{DfsphWork, SolveReport};
use crate::scheme::{self, IterationReport, Scheme};
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::model::{Model, SchemeKind, Setup};
use sph_core::probes::ProbeReading;
use sph_core::scene::Scene;
use sph_core::{
    Real, Snapshot, Solver, SolverError, SolverState, StageTime, StepStats, has_landed,
};
use std::sync::Arc;

/// SPH on the CPU in precision `T` and dimension `D`, driven by executor `X`
/// ([`Serial`](crate::Serial) or [`Rayon`](crate::Rayon)). Every line of
/// physics is shared by both executors; results are bitwise identical.
///
/// A step runs the model's scheme ([`scheme`](crate::scheme)): an ordered
/// list of stages. Particle arrays are kept in cell (Z-order) order,
/// reordered every `numerics.reorder_every` steps; `ids` map back to the
/// scene's order.
///
/// # Example
/// ```
/// use sph_core::{Solver, scene::Scene};
/// use sph_cpu::{CpuSolver, Serial};
/// let scene = Scene::from_toml_str(include_str!("../../sph-core/tests/data/minimal_2d.toml")).unwrap();
/// let mut solver = CpuSolver::<f64, 2, Serial>::new(&scene, Serial).unwrap();
/// solver.advance_to(1e-3).unwrap();
/// assert_eq!(solver.stats().step, 10);
/// assert_eq!(solver.snapshot().unwrap().ids[3], 3);
/// ```
pub struct CpuSolver<T: Real, const D: usize, X: Executor> {
    pub(crate) model: Model<T, D>,
    pub(crate) walls: Walls<T, D>,
    pub(crate) exec: X,
    pub(crate) scheme: Arc<Scheme<Self>>,
    // State, in internal order.
    pub(crate) x: Vec<SVector<T, D>>,
    pub(crate) v: Vec<SVector<T, D>>,
    pub(crate) m: Vec<T>,
    pub(crate) rho: Vec<T>,
    pub(crate) p: Vec<T>,
    pub(crate) id: Vec<u32>,
    /// State a scheme keeps from step to step (warm starts), permuted with
    /// the particles; empty for schemes without any.
    pub(crate) carried: Vec<T>,
    // Scratch of one step.
    pub(crate) x_new: Vec<SVector<T, D>>,
    pub(crate) v_new: Vec<SVector<T, D>>,
    pub(crate) rho_new: Vec<T>,
    pub(crate) p_new: Vec<T>,
    /// Continuity density: rho at the end of the step, and `rho drho/dp`.
    pub(crate) rho_next: Vec<T>,
    pub(crate) drho_q: Vec<T>,
    /// The density diffusion's stiffness of each particle, from the force
    /// pass (zero without diffusion or CFL).
    pub(crate) diffusion_stiffness: Vec<T>,
    pub(crate) a: Vec<SVector<T, D>>,
    pub(crate) p_over_rho2: Vec<T>,
    pub(crate) volume: Vec<T>,
    /// Particle shifting's shifts of the step (empty without shifting).
    pub(crate) shift: Vec<Shift<T, D>>,
    pub(crate) wall: Vec<Option<WallSample<T, D>>>,
    pub(crate) grid: Grid<D>,
    /// The grid of the latest probe sample's positions (apart from the
    /// step's, so that sampling leaves the steps as they were).
    pub(crate) probe_grid: Grid<D>,
    pub(crate) neighbours: NeighbourList,
    /// DFSPH's work arrays and solve reports (empty for other schemes).
    pub(crate) dfsph: DfsphWork<T, D>,
    /// The step being taken.
    pub(crate) current: StepInProgress<T>,
    /// Each stage's wall time since the solver was built (`Solver::stage_times`).
    pub(crate) stage_clocks: Vec<StageTime>,
    // Bookkeeping.
    pub(crate) time: f64,
    pub(crate) stats: StepStats,
}

/// What the stages of the step under way hand on to each other.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct StepInProgress<T> {
    /// The step's number (the first step is 1).
    pub number: u64,
    /// The longest step allowed (to land on a time).
    pub max_dt: Option<f64>,
    /// The step's dt, once chosen.
    pub dt: T,
    /// Guard activations in this step.
    pub guarded: u64,
    /// Largest speed after the step.
    pub vmax: T,
    /// Particles inside the solid after the step.
    pub outside: u64,
    /// The convergence measure of the iterated group under way.
    pub residual: f64,
}

impl<T: Real, const D: usize, X: Executor> std::fmt::Debug for CpuSolver<T, D, X> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "CpuSolver<{}, {D}, {}>({} particles, {:?})",
            T::NAME,
            self.exec.name(),
            self.x.len(),
            self.scheme
        )
    }
}

impl<T: Real, const D: usize, X: Executor> CpuSolver<T, D, X> {
    /// Builds the solver for `scene` (validated here) on executor `exec`,
    /// and computes the initial densities (by summation, or rho0 for the
    /// continuity equation).
    pub fn new(scene: &Scene, exec: X) -> Result<Self, SolverError> {
        Self::from_setup(Setup::new(scene)?, exec)
    }

    /// Builds the solver for a resolved model and its initial particles
    /// (what [`new`](Self::new) resolves from a scene).
    pub fn from_setup(setup: Setup<T, D>, exec: X) -> Result<Self, SolverError> {
        let Setup { model, particles } = setup;
        let walls = Walls::new(&model.walls)?;
        let scheme = Arc::new(scheme::for_model(&model));
        let rest_density = model.rest_density;
        let rest_pressure = model
            .pressure
            .eos
            .map_or(T::zero(), |eos| eos.pressure(rest_density));
        let n = particles.positions.len();
        let id = (0..n as u32).collect();
        let mut solver = Self {
            model,
            walls,
            exec,
            scheme: Arc::clone(&scheme),
            x: particles.positions,
            v: particles.velocities,
            m: particles.masses,
            // Continuity density starts at the particles' densities (rho0,
            // or an initial flow's); summation overwrites them.
            rho: particles.densities,
            p: vec![rest_pressure; n],
            id,
            carried: Vec::new(),
            x_new: vec![SVector::zeros(); n],
            v_new: vec![SVector::zeros(); n],
            rho_new: vec![T::zero(); n],
            p_new: vec![T::zero(); n],
            rho_next: Vec::new(),
            drho_q: Vec::new(),
            diffusion_stiffness: Vec::new(),
            a: vec![SVector::zeros(); n],
            p_over_rho2: vec![T::zero(); n],
            volume: vec![T::zero(); n],
            shift: Vec::new(),
            wall: Vec::new(),
            grid: Grid::default(),
            probe_grid: Grid::default(),
            neighbours: NeighbourList::default(),
            dfsph: DfsphWork::default(),
            current: StepInProgress::default(),
            stage_clocks: scheme.stage_clocks(),
            time: 0.0,
            stats: StepStats::default(),
        };
        solver.carried = match solver.model.scheme {
            SchemeKind::Relaxation { .. } => vec![T::one(); n],
            // DFSPH's pressure stiffnesses start at zero (no warm start).
            scheme => vec![T::zero(); scheme.carried_fields() * n],
        };
        solver.reorder();
        solver.neighbour_stage();
        solver.density_stage();
        std::mem::swap(&mut solver.rho, &mut solver.rho_new);
        std::mem::swap(&mut solver.p, &mut solver.p_new);
        solver.stats = StepStats {
            neighbours: solver.neighbours.stats(),
            max_speed: solver.max_speed(&solver.v).as_f64(),
            particles_outside: solver.count_outside(&solver.x),
            ..StepStats::default()
        };
        (
            solver.stats.max_density_error,
            solver.stats.mean_density_error,
        ) = solver.density_errors();
        Ok(solver)
    }

    /// The model this solver was built with.
    pub fn model(&self) -> &Model<T, D> {
        &self.model
    }

    /// The walls this solver applies.
    pub fn walls(&self) -> &Walls<T, D> {
        &self.walls
    }

    /// The stages of one step, in order (an iterated group as
    /// `name[stage, ...]`).
    #[must_use]
    pub fn scheme_outline(&self) -> Vec<String> {
        self.scheme.outline()
    }

    /// The neighbour lists of the latest step (internal order).
    pub fn neighbours(&self) -> &NeighbourList {
        &self.neighbours
    }

    /// Positions in internal order, with `ids()` giving each one's id.
    pub fn positions(&self) -> &[SVector<T, D>] {
        &self.x
    }

    /// Particle ids in internal order.
    pub fn ids(&self) -> &[u32] {
        &self.id
    }

    /// Masses in id order.
    #[must_use]
    pub fn masses(&self) -> Vec<f64> {
        let mut out = vec![0.0; self.m.len()];
        for (k, &i) in self.id.iter().enumerate() {
            out[i as usize] = self.m[k].as_f64();
        }
        out
    }

    /// The fields a scheme carries from step to step (the relaxation
    /// scheme's weights; DFSPH's stiffnesses and its power iteration's
    /// vector), field-major, each in id order; empty for schemes without
    /// any.
    #[must_use]
    pub fn carried(&self) -> Vec<f64> {
        let n = self.id.len();
        let mut out = vec![0.0; self.carried.len()];
        for (k, &c) in self.carried.iter().enumerate() {
            let (field, slot) = (k / n.max(1), k % n.max(1));
            out[field * n + self.id[slot] as usize] = c.as_f64();
        }
        out
    }

    /// How DFSPH's two solves went in the latest step (divergence, then
    /// density); defaults for other schemes.
    #[must_use]
    pub fn solve_reports(&self) -> [SolveReport; 2] {
        self.dfsph.reports
    }

    /// Replaces every particle's velocity by `f(id, position)`, for set-ups
    /// the scene format cannot express (a velocity field).
    pub fn set_velocities(&mut self, f: impl Fn(u32, &SVector<T, D>) -> SVector<T, D>) {
        for k in 0..self.x.len() {
            self.v[k] = f(self.id[k], &self.x[k]);
        }
    }

    /// One step of at most `max_dt`: the scheme's stages in order. An error
    /// leaves the state of the last completed step.
    pub(crate) fn advance(&mut self, max_dt: Option<f64>) -> Result<StepStats, SolverError> {
        self.current = StepInProgress {
            number: self.stats.step + 1,
            max_dt,
            ..StepInProgress::default()
        };
        let scheme = Arc::clone(&self.scheme);
        self.dfsph.reports = [SolveReport::default(); 2];
        let before = (self.stats.unconverged_solves, self.stats.solve_iterations);
        let mut clocks = std::mem::take(&mut self.stage_clocks);
        let exec = self.exec.clone();
        let run = exec.install(|| scheme.run_timed(self, &mut clocks));
        self.stage_clocks = clocks;
        let reports = run?;
        if let SchemeKind::Dfsph(_) = self.model.scheme {
            let [divergence, density] = self.dfsph.reports;
            self.stats.divergence_solve = divergence.stats();
            self.stats.density_solve = density.stats();
            self.stats.iterations = divergence.iterations + density.iterations;
            self.stats.unconverged_solves =
                before.0 + u64::from(!divergence.converged) + u64::from(!density.converged);
            self.stats.solve_iterations = before.1 + u64::from(self.stats.iterations);
        } else {
            self.stats.iterations = reports.iter().map(|r: &IterationReport| r.iterations).sum();
        }
        Ok(self.stats)
    }
}

impl<T: Real, const D: usize, X: Executor> Solver<D> for CpuSolver<T, D, X> {
    fn step(&mut self) -> Result<StepStats, SolverError> {
        self.advance(None)
    }

    fn step_at_most(&mut self, max_dt: f64) -> Result<StepStats, SolverError> {
        self.advance(Some(max_dt))
    }

    fn advance_to(&mut self, t: f64) -> Result<StepStats, SolverError> {
        // Land on t: the last step is shortened.
        while !has_landed(self.time, t, self.stats.dt) {
            self.advance(Some(t - self.time))?;
        }
        Ok(self.stats())
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn len(&self) -> usize {
        self.x.len()
    }

    fn stage_times(&self) -> Vec<StageTime> {
        self.stage_clocks.clone()
    }

    fn snapshot(&self) -> Result<Snapshot<D>, SolverError> {
        let n = self.x.len();
        let mut s = Snapshot {
            time: self.time,
            step: self.stats.step,
            ids: (0..n as u32).collect(),
            positions: vec![SVector::zeros(); n],
            velocities: vec![SVector::zeros(); n],
            densities: vec![0.0; n],
            pressures: vec![0.0; n],
        };
        for (k, &i) in self.id.iter().enumerate() {
            let i = i as usize;
            s.positions[i] = self.x[k].map(Real::as_f64);
            s.velocities[i] = self.v[k].map(Real::as_f64);
            s.densities[i] = self.rho[k].as_f64();
            s.pressures[i] = self.p[k].as_f64();
        }
        Ok(s)
    }

    /// The statistics booked by the latest step: no pass over the
    /// particles (the count outside the walls is taken as the step moves
    /// them).
    fn stats(&self) -> StepStats {
        self.stats
    }

    fn backend(&self) -> &'static str {
        self.exec.name()
    }

    fn probe(&mut self) -> Result<Vec<ProbeReading>, SolverError> {
        let sums = self.probe_sums();
        Ok(self.model.probes.readings(&sums))
    }

    fn save_state(&self) -> Result<SolverState<D>, SolverError> {
        Ok(self.save())
    }

    fn restore_state(&mut self, state: &SolverState<D>) -> Result<(), SolverError> {
        self.restore(state)
    }
}
