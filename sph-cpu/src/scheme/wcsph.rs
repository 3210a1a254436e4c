//! Explicit weakly compressible SPH (Monaghan 1994; Becker & Teschner
//! 2007), the step of DESIGN section 4: neighbours, density and the
//! equation of state, forces, the time step, symplectic Euler, guard and
//! stability checks, commit.

mod forces;

use super::{Node, Scheme, work};
use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use crate::physics;
use crate::step::Bad;
use nalgebra::SVector;
use sph_core::model::{Continuity, Model, TimeStepping};
use sph_core::{Displace, OpenAxes, Real, SolverError};

/// The wcsph step for `model`: only the stages its terms need (the
/// continuity stage only with the continuity equation's density).
pub(crate) fn scheme<T: Real, const D: usize, X: Executor>(
    model: &Model<T, D>,
) -> Scheme<CpuSolver<T, D, X>> {
    let mut nodes: Vec<Node<CpuSolver<T, D, X>>> = super::summed_density_opening();
    nodes.extend([
        Node::counted(
            "forces",
            |s: &mut CpuSolver<T, D, X>| {
                s.force_stage();
                Ok(())
            },
            work::forces,
        ),
        Node::counted("time step", CpuSolver::time_step_stage, work::time_step),
        Node::counted("kick", kick, work::kick),
    ]);
    if model.density.continuity.is_some() {
        nodes.push(Node::counted("continuity", continuity, work::continuity));
    }
    if model.shifting.is_some() {
        nodes.push(Node::counted("shifting", shifting, work::shifting));
    }
    nodes.push(Node::counted("drift", drift, work::drift));
    nodes.push(Node::counted("commit", commit, work::commit));
    Scheme {
        name: "wcsph",
        nodes,
    }
}

impl<T: Real, const D: usize, X: Executor> CpuSolver<T, D, X> {
    /// Stage 4: the acceleration of every particle from the densities and
    /// pressures of [`density_stage`](Self::density_stage), with the
    /// per-particle factors of the pair terms formed once. Public for stage
    /// benchmarks.
    pub fn force_stage(&mut self) {
        let (m, rho, p) = (&self.m, &self.rho_new, &self.p_new);
        self.exec.for_chunks2(
            &mut self.p_over_rho2,
            &mut self.volume,
            |start, pr2, vol| {
                for k in 0..pr2.len() {
                    let i = start + k;
                    pr2[k] = p[i] / (rho[i] * rho[i]);
                    vol[k] = m[i] / rho[i];
                }
            },
        );
        let domain = self.model.domain;
        if domain.is_periodic() {
            self.accelerations(&domain);
        } else {
            self.accelerations(OpenAxes);
        }
    }

    /// Every particle's acceleration, displacements by `disp`.
    fn accelerations<P: Displace<T, D>>(&mut self, disp: P) {
        let (model, walls) = (&self.model, &self.walls);
        let state = crate::physics::force_state!(self);
        let (nb, wall) = (&self.neighbours, &self.wall);
        // The density diffusion's stiffness for the CFL step's limit, where
        // it has one.
        let stiffness = diffusion_stiffness(&self.model);
        self.diffusion_stiffness.resize(self.x.len(), T::zero());
        self.exec.for_chunks2(
            &mut self.a,
            &mut self.diffusion_stiffness,
            |start, out, ks| {
                forces::accelerations(
                    model,
                    disp,
                    walls,
                    start,
                    nb,
                    &state,
                    wall,
                    stiffness,
                    (out, ks),
                );
            },
        );
    }
}

/// The density diffusion's stiffness factor where the CFL step takes
/// its limit (the continuity density with diffusion, CFL stepping): the
/// force pass then sums each particle's stiffness bound.
pub(crate) fn diffusion_stiffness<T: Real, const D: usize>(model: &Model<T, D>) -> Option<T> {
    match (model.density.continuity, model.time_step) {
        (Some(c), TimeStepping::Cfl { .. }) if c.diffusion > T::zero() => Some(c.diffusion),
        _ => None,
    }
}

/// Velocities first (symplectic Euler): `v + a dt`, relaxed while the
/// scene's damping lasts (`v <- (v + a dt) / (1 + rate dt)`). The
/// continuity equation then moves the density with the velocities the
/// positions will move with.
fn kick<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    let relax = match s.model.damping {
        Some(d) if s.time < d.until => T::of(1.0 / (1.0 + d.rate * dt.as_f64())),
        _ => T::one(),
    };
    let (v, a) = (&s.v, &s.a);
    s.exec.for_chunks(&mut s.v_new, |start, vs| {
        for (k, vn) in vs.iter_mut().enumerate() {
            let i = start + k;
            *vn = (v[i] + a[i] * dt) * relax;
        }
    });
    Ok(())
}

/// The continuity equation's density at the end of the step, from the
/// kicked velocities at the step's positions; with a clamped equation of
/// state at least the rest density
/// ([`Eos::density_floor`](sph_core::eos::Eos::density_floor)).
fn continuity<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let Some(c) = s.model.density.continuity else {
        return Ok(());
    };
    let domain = s.model.domain;
    if domain.is_periodic() {
        continuity_with(s, &c, &domain)
    } else {
        continuity_with(s, &c, OpenAxes)
    }
}

/// [`continuity`] with displacements by `disp`.
fn continuity_with<T: Real, const D: usize, X: Executor, P: Displace<T, D>>(
    s: &mut CpuSolver<T, D, X>,
    c: &Continuity<T>,
    disp: P,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    let n = s.x.len();
    let (model, walls) = (&s.model, &s.walls);
    let eos = s.state_equation()?;
    s.drho_q.resize(n, T::zero());
    let rho = &s.rho;
    s.exec.for_chunks(&mut s.drho_q, |start, out| {
        for (k, q) in out.iter_mut().enumerate() {
            *q = eos.hydrostatic_q(rho[start + k]);
        }
    });
    let (x, m, nb, wall, vn, q) = (&s.x, &s.m, &s.neighbours, &s.wall, &s.v_new, &s.drho_q);
    let floor = eos.density_floor();
    s.rho_next.resize(n, T::zero());
    s.exec.for_chunks(&mut s.rho_next, |start, out| {
        for (k, r) in out.iter_mut().enumerate() {
            let i = start + k;
            let w = wall.get(i).and_then(Option::as_ref);
            let neighbours = nb.of(i);
            *r = rho[i]
                + dt * physics::density_rate(
                    model, disp, walls, c, i, neighbours, x, vn, m, rho, q, w,
                );
        }
    });
    // A blow-up is the update's own (a floored NaN or negative would hide
    // it); the floor then keeps a clamped law's densities in its range.
    if let Some(b) = s.first_bad_density(&s.rho_next) {
        return Err(s.unstable(b));
    }
    if let Some(f) = floor {
        s.exec.for_chunks(&mut s.rho_next, |_, out| {
            for r in out {
                *r = r.max(f);
            }
        });
    }
    Ok(())
}

/// Particle shifting (Lind et al. 2012): each particle's shift from the
/// step's positions, velocities and densities; the kicked velocity and
/// (continuity equation) the new density carried along with it. The drift
/// adds the shift to `v dt`.
fn shifting<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    shifts(s)?;
    shift_corrections(s)
}

/// Stage: each particle's shift (Lind et al. 2012) from the step's
/// positions, velocities (its start's), densities and volumes, over the
/// step's dt, into `shift`; nothing moves yet.
pub(crate) fn shifts<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let domain = s.model.domain;
    if domain.is_periodic() {
        shifts_with(s, &domain);
    } else {
        shifts_with(s, OpenAxes);
    }
    Ok(())
}

/// [`shifts`] with displacements by `disp`.
fn shifts_with<T: Real, const D: usize, X: Executor, P: Displace<T, D>>(
    s: &mut CpuSolver<T, D, X>,
    disp: P,
) {
    let Some(shifting) = s.model.shifting else {
        return;
    };
    let dt = s.current.dt;
    let n = s.x.len();
    let (model, walls, nb, wall) = (&s.model, &s.walls, &s.neighbours, &s.wall);
    let state = physics::ShiftState {
        x: &s.x,
        v: &s.v,
        rho: &s.rho_new,
        volume: &s.volume,
    };
    let speed = s.max_speed(&s.v);
    let zero = physics::Shift {
        dr: SVector::zeros(),
        dv: SVector::zeros(),
        drho: T::zero(),
    };
    s.shift.resize(n, zero);
    s.exec.for_chunks(&mut s.shift, |start, out| {
        for (k, sh) in out.iter_mut().enumerate() {
            let i = start + k;
            *sh = physics::shift(
                model,
                &shifting,
                disp,
                walls,
                i,
                nb.of(i),
                state,
                wall.get(i).and_then(Option::as_ref),
                dt,
                speed,
            );
        }
    });
}

/// Stage: the shift's corrections, `(dr . grad) v` to the step's new
/// velocities and (continuity equation) `dr . grad rho` to its new
/// densities (Lind et al. 2012).
pub(crate) fn shift_corrections<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    if s.model.shifting.is_none() {
        return Ok(());
    }
    let shift = &s.shift;
    s.exec.for_chunks(&mut s.v_new, |start, vs| {
        for (k, v) in vs.iter_mut().enumerate() {
            *v += shift[start + k].dv;
        }
    });
    if s.model.density.continuity.is_some() {
        s.exec.for_chunks(&mut s.rho_next, |start, rs| {
            for (k, r) in rs.iter_mut().enumerate() {
                *r += shift[start + k].drho;
            }
        });
    }
    Ok(())
}

/// Positions `x + v dt` (plus the step's shift, with particle shifting)
/// with the kicked velocities, then the guard, the
/// stability check (finite position, speed below the limit) and the count
/// of particles inside the solid.
pub(crate) fn drift<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    let limit2 = s.model.speed_limit * s.model.speed_limit;
    let (x, ids, walls, domain) = (&s.x, &s.id, &s.walls, &s.model.domain);
    let shift = &s.shift;
    let results = s
        .exec
        .for_chunks2(&mut s.x_new, &mut s.v_new, |start, xs, vs| {
            let mut guarded = 0u64;
            let mut outside = 0u64;
            let mut bad: Bad = None;
            let mut vmax2 = T::zero();
            for k in 0..xs.len() {
                let i = start + k;
                let mut vn = vs[k];
                let moved = match shift.get(i) {
                    Some(sh) => x[i] + vn * dt + sh.dr,
                    None => x[i] + vn * dt,
                };
                let mut xn = domain.wrap(&moved);
                if walls.guard(&mut xn, &mut vn) {
                    guarded += 1;
                }
                outside += u64::from(walls.is_outside(&xn));
                let v2 = vn.norm_squared();
                let problem = if !xn.iter().all(|c| c.finite()) {
                    Some(("position", xn.norm().as_f64()))
                } else if !v2.finite() || v2 > limit2 {
                    Some(("velocity", v2.sqrt().as_f64()))
                } else {
                    None
                };
                if let Some((q, val)) = problem
                    && bad.is_none_or(|b| ids[i] < b.0)
                {
                    bad = Some((ids[i], q, val));
                }
                vmax2 = vmax2.max(v2);
                xs[k] = xn;
                vs[k] = vn;
            }
            (guarded, outside, bad, vmax2)
        });
    s.current.guarded = results.iter().map(|r| r.0).sum();
    s.current.outside = results.iter().map(|r| r.1).sum();
    s.current.vmax = results.iter().map(|r| r.3).fold(T::zero(), T::max).sqrt();
    match s.first_bad(results.into_iter().map(|r| r.2).collect()) {
        Some(b) => Err(s.unstable(b)),
        None => Ok(()),
    }
}

/// Every check passed: the new state replaces the old, and the step is
/// booked.
pub(crate) fn commit<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    std::mem::swap(&mut s.x, &mut s.x_new);
    std::mem::swap(&mut s.v, &mut s.v_new);
    if s.model.density.continuity.is_some() {
        std::mem::swap(&mut s.rho, &mut s.rho_next);
        let eos = s.state_equation()?;
        let rho = &s.rho;
        s.exec.for_chunks(&mut s.p, |start, p| {
            for (k, p) in p.iter_mut().enumerate() {
                *p = eos.pressure(rho[start + k]);
            }
        });
    } else {
        std::mem::swap(&mut s.rho, &mut s.rho_new);
        std::mem::swap(&mut s.p, &mut s.p_new);
    }
    s.book_step();
    Ok(())
}
