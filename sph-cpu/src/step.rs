//! The stages any scheme shares: reordering, neighbours and wall samples,
//! summed density, the time step, the stability checks and the
//! bookkeeping of a completed step (DESIGN section 4).

use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use crate::neighbour_search;
use crate::physics::{self, cfl_time_step};
use crate::reorder::{permute, z_order};
use nalgebra::SVector;
use sph_core::diffusion_time_step;
use sph_core::eos::Eos;
use sph_core::model::{SchemeKind, TimeStepping};
use sph_core::{Displace, OpenAxes, Real, SolveStats, SolverError, StepStats};

/// A particle that failed the stability check: id, quantity, value.
pub(crate) type Bad = Option<(u32, &'static str, f64)>;

impl<T: Real, const D: usize, X: Executor> CpuSolver<T, D, X> {
    /// Reorders the particle arrays by the Z-order of their cells.
    pub(crate) fn reorder(&mut self) {
        let perm = z_order(&self.x, self.model.h);
        permute(&mut self.x, &perm);
        permute(&mut self.v, &perm);
        permute(&mut self.m, &perm);
        permute(&mut self.rho, &perm);
        permute(&mut self.p, &perm);
        permute(&mut self.id, &perm);
        let n = self.x.len();
        if n > 0 && !self.carried.is_empty() {
            // Field-major: each field permuted on its own.
            let fields: Vec<Vec<T>> = self.carried.chunks(n).map(<[T]>::to_vec).collect();
            self.carried.clear();
            for mut f in fields {
                permute(&mut f, &perm);
                self.carried.extend_from_slice(&f);
            }
        }
    }

    /// Stage: the Z-order reorder, every `numerics.reorder_every` steps.
    pub(crate) fn reorder_stage(&mut self) -> Result<(), SolverError> {
        if self.stats.step.is_multiple_of(self.model.reorder_every) {
            self.reorder();
        }
        Ok(())
    }

    /// Stages 1-2: grid and neighbour lists, and the wall samples of every
    /// particle (when the scene has wall forces). Public for stage
    /// benchmarks and profiling; [`step`](sph_core::Solver::step) runs it.
    ///
    /// Where the step's density is the weakly compressible scheme's sum,
    /// each particle's fluid share is summed as its list is filtered
    /// ([`physics::lists_and_densities`]), and the density stage only adds
    /// the walls' share.
    pub fn neighbour_stage(&mut self) {
        if self.sums_density_in_search() {
            physics::lists_and_densities(
                &self.exec,
                &self.model,
                &self.model.domain,
                &self.x,
                &self.m,
                &mut self.grid,
                &mut self.neighbours,
            );
        } else {
            neighbour_search::build(
                &self.exec,
                &self.model.domain,
                &self.x,
                self.model.h,
                &mut self.grid,
                &mut self.neighbours,
            );
        }
        let walls = &self.walls;
        let x = &self.x;
        if self.model.walls.has_forces() {
            self.wall.resize(x.len(), None);
            self.exec.for_chunks(&mut self.wall, |start, out| {
                for (k, w) in out.iter_mut().enumerate() {
                    *w = walls.sample(&x[start + k]);
                }
            });
        } else {
            self.wall.clear();
        }
    }

    /// Stage 3: density and pressure of every particle from the current
    /// neighbour lists (into the step's scratch; the state is unchanged).
    /// With the continuity equation density and pressure are state (the
    /// pressure formed when the density was): both are copied.
    pub fn density_stage(&mut self) {
        if self.model.density.continuity.is_some() {
            self.carry_density();
            return;
        }
        let domain = self.model.domain;
        if domain.is_periodic() {
            self.summed_density(&domain);
        } else {
            self.summed_density(OpenAxes);
        }
    }

    /// Whether the neighbour search sums the density: the weakly
    /// compressible scheme's summed density (DFSPH sums its own with its
    /// factors, the relaxation scheme weights its masses).
    fn sums_density_in_search(&self) -> bool {
        self.model.density.continuity.is_none() && matches!(self.model.scheme, SchemeKind::Wcsph)
    }

    /// With the continuity density: the step starts from the carried
    /// densities and pressures.
    pub(crate) fn carry_density(&mut self) {
        self.rho_new.clone_from(&self.rho);
        self.p_new.clone_from(&self.p);
    }

    /// The summed densities and their pressures (by the equation of
    /// state; without one, DFSPH's, the pressures are left to its solve),
    /// displacements by `disp`.
    fn summed_density<P: Displace<T, D>>(&mut self, disp: P) {
        let (model, walls) = (&self.model, &self.walls);
        let (x, m, nb, wall) = (&self.x, &self.m, &self.neighbours, &self.wall);
        let eos = model.pressure.eos;
        let listed = nb.has_sums();
        self.exec
            .for_chunks2(&mut self.rho_new, &mut self.p_new, |start, rho, p| {
                if listed {
                    physics::listed_densities(walls, start, nb, wall, rho);
                } else {
                    physics::densities(model, disp, walls, start, nb, x, m, wall, rho);
                }
                if let Some(eos) = &eos {
                    for (p, &rho) in p.iter_mut().zip(rho.iter()) {
                        *p = eos.pressure(rho);
                    }
                }
            });
    }

    /// The equation of state of a scheme that takes pressure from one
    /// (scene validation gives every such scene one).
    pub(crate) fn state_equation(&self) -> Result<Eos<T>, SolverError> {
        self.model.pressure.eos.ok_or_else(|| {
            SolverError::Unsupported(format!(
                "the {} scheme takes pressure from an equation of state, and this model has none",
                self.model.scheme.name()
            ))
        })
    }

    /// The largest `|v|`.
    pub(crate) fn max_speed(&self, v: &[SVector<T, D>]) -> T {
        let m = self.exec.map_chunks(v.len(), |r| {
            r.map(|i| v[i].norm_squared()).fold(T::zero(), T::max)
        });
        m.into_iter().fold(T::zero(), T::max).sqrt()
    }

    /// Particles of `x` inside the solid (`phi < 0`).
    pub(crate) fn count_outside(&self, x: &[SVector<T, D>]) -> u64 {
        let walls = &self.walls;
        let counts = self.exec.map_chunks(x.len(), |r| {
            r.filter(|&i| walls.is_outside(&x[i])).count() as u64
        });
        counts.iter().sum()
    }

    /// `(max, mean)` of `|rho - rho0| / rho0` over the densities the step
    /// used (fixed-order sums): summed from its positions, or the
    /// continuity equation's at its start.
    pub(crate) fn density_errors(&self) -> (f64, f64) {
        let rho0 = self.model.rest_density.as_f64();
        let rho = if self.model.density.continuity.is_some() {
            &self.rho_new
        } else {
            &self.rho
        };
        let parts = self.exec.map_chunks(rho.len(), |r| {
            r.map(|i| (rho[i].as_f64() - rho0).abs() / rho0)
                .fold((0.0f64, 0.0f64), |(mx, s), e| (mx.max(e), s + e))
        });
        let (mx, sum) = parts
            .into_iter()
            .fold((0.0, 0.0), |(a, b), (c, d)| (f64::max(a, c), b + d));
        (
            mx,
            if rho.is_empty() {
                0.0
            } else {
                sum / rho.len() as f64
            },
        )
    }

    /// The `Unstable` error of the step under way for a failed particle.
    pub(crate) fn unstable(&self, bad: (u32, &'static str, f64)) -> SolverError {
        SolverError::Unstable {
            step: self.current.number,
            particle: bad.0 as usize,
            quantity: bad.1,
            value: bad.2,
        }
    }

    /// The first (lowest id) of the per-chunk failures.
    pub(crate) fn first_bad(&self, found: Vec<Bad>) -> Bad {
        found.into_iter().flatten().min_by_key(|b| b.0)
    }

    /// The first (lowest id) particle of `rho` whose density is not finite
    /// and positive.
    pub(crate) fn first_bad_density(&self, rho: &[T]) -> Bad {
        let ids = &self.id;
        let bad = self.exec.map_chunks(rho.len(), |r| {
            r.filter(|&i| !(rho[i].finite() && rho[i] > T::zero()))
                .map(|i| (ids[i], "density", rho[i].as_f64()))
                .min_by_key(|b| b.0)
        });
        self.first_bad(bad)
    }

    /// Stage: the densities the step uses are checked before anything
    /// moves.
    pub(crate) fn check_density_stage(&mut self) -> Result<(), SolverError> {
        match self.first_bad_density(&self.rho_new) {
            Some(b) => Err(self.unstable(b)),
            None => Ok(()),
        }
    }

    /// Stage: the step's dt, the scene's fixed one or the CFL step from
    /// this step's speeds and accelerations, never above the step's
    /// `max_dt` ([`sph_core::landing_step`]).
    pub(crate) fn time_step_stage(&mut self) -> Result<(), SolverError> {
        let dt = match self.model.time_step {
            TimeStepping::Fixed { dt } => T::of(dt),
            TimeStepping::Cfl {
                lambda_v,
                lambda_f,
                lambda_nu,
                lambda_delta,
                dt_min,
                dt_max,
            } => {
                let a = &self.a;
                let amax = self.exec.map_chunks(a.len(), |r| {
                    r.map(|i| a[i].norm_squared()).fold(T::zero(), T::max)
                });
                let amax = amax.into_iter().fold(T::zero(), T::max).sqrt();
                let k = &self.diffusion_stiffness;
                let kmax = self
                    .exec
                    .map_chunks(k.len(), |r| r.map(|i| k[i]).fold(T::zero(), T::max));
                let kmax = kmax.into_iter().fold(T::zero(), T::max);
                let m = &self.model;
                let cfl = cfl_time_step(
                    (lambda_v, lambda_f, lambda_nu),
                    m.h,
                    m.sound_speed,
                    self.max_speed(&self.v),
                    amax,
                    m.kinematic_viscosity,
                );
                let cfl = match diffusion_time_step(lambda_delta, kmax) {
                    Some(d) => Some(cfl.map_or(d, |c| c.min(d))),
                    None => cfl,
                };
                match sph_core::bounded_cfl_step(cfl.map(Real::as_f64), dt_min, dt_max) {
                    Ok(dt) => T::of(dt),
                    Err(dt) => {
                        return Err(SolverError::Unstable {
                            step: self.current.number,
                            particle: self.argmax_acceleration(),
                            quantity: "time step (CFL below dt_min)",
                            value: dt,
                        });
                    }
                }
            }
        };
        let cfl = matches!(self.model.time_step, TimeStepping::Cfl { .. });
        self.current.dt = T::of(sph_core::landing_step(
            dt.as_f64(),
            self.current.max_dt,
            cfl,
        ));
        Ok(())
    }

    /// Id of the particle with the largest acceleration (lowest id on ties).
    fn argmax_acceleration(&self) -> usize {
        let mut best = (T::zero(), u32::MAX);
        for (k, a) in self.a.iter().enumerate() {
            let a2 = a.norm_squared();
            if a2 > best.0 || (a2 == best.0 && self.id[k] < best.1) {
                best = (a2, self.id[k]);
            }
        }
        best.1 as usize
    }

    /// Books a completed step: time, dt bounds, neighbour and density
    /// statistics, the guard's and the walls' counts.
    pub(crate) fn book_step(&mut self) {
        let dt64 = self.current.dt.as_f64();
        self.time += dt64;
        let first = self.stats.step == 0;
        let (max_err, mean_err) = self.density_errors();
        self.stats = StepStats {
            step: self.current.number,
            time: self.time,
            dt: dt64,
            dt_min: if first {
                dt64
            } else {
                self.stats.dt_min.min(dt64)
            },
            dt_max: if first {
                dt64
            } else {
                self.stats.dt_max.max(dt64)
            },
            neighbours: self.neighbours.stats(),
            max_speed: self.current.vmax.as_f64(),
            max_density_error: max_err,
            mean_density_error: mean_err,
            guard_activations: self.stats.guard_activations + self.current.guarded,
            particles_outside: self.current.outside,
            iterations: 0,
            divergence_solve: SolveStats::default(),
            density_solve: SolveStats::default(),
            unconverged_solves: self.stats.unconverged_solves,
            solve_iterations: self.stats.solve_iterations,
        };
    }
}
