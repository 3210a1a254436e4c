//! A test scheme for the iteration construct (`SchemeKind::Relaxation`):
//! per-particle weights `s_i` relaxed by Richardson's iteration until the
//! weighted summed density `rho_i(s) = sum_j m_j s_j W_ij` (plus the walls'
//! share) equals the rest density, warm-started from the previous step.
//! Nothing moves. An implicit pressure solver has the same shape: a field
//! updated from neighbour sums until a global residual falls below a
//! tolerance.

use super::{Iteration, Node, Scheme};
use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use crate::physics;
use sph_core::model::{Model, SchemeKind, TimeStepping};
use sph_core::{Displace, OpenAxes, Real, SolverError};

/// The relaxation step for `model`, whose scheme is
/// [`SchemeKind::Relaxation`].
pub(crate) fn scheme<T: Real, const D: usize, X: Executor>(
    model: &Model<T, D>,
) -> Scheme<CpuSolver<T, D, X>> {
    let (tolerance, max_iterations) = match model.scheme {
        SchemeKind::Relaxation {
            tolerance,
            max_iterations,
        } => (tolerance, max_iterations),
        SchemeKind::Wcsph | SchemeKind::Dfsph(_) => (0.0, 1),
    };
    Scheme {
        name: "relaxation",
        nodes: vec![
            Node::stage("reorder", CpuSolver::reorder_stage),
            Node::stage("neighbours", |s| {
                s.neighbour_stage();
                Ok(())
            }),
            Node::stage("weighted density", weighted_density),
            Node::Iterate(Iteration {
                name: "relax",
                body: vec![
                    Node::stage("update weights", update_weights),
                    Node::stage("weighted density", weighted_density),
                ],
                residual: |s| s.current.residual,
                tolerance,
                max_iterations,
            }),
            Node::stage("commit", commit),
        ],
    }
}

/// `rho_i(s)` into the step's densities, and the residual `mean |rho0 -
/// rho_i(s)| / rho0` (a fixed-order sum).
fn weighted_density<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let domain = s.model.domain;
    if domain.is_periodic() {
        weighted_density_with(s, &domain)
    } else {
        weighted_density_with(s, OpenAxes)
    }
}

/// [`weighted_density`] with displacements by `disp`.
fn weighted_density_with<T: Real, const D: usize, X: Executor, P: Displace<T, D>>(
    s: &mut CpuSolver<T, D, X>,
    disp: P,
) -> Result<(), SolverError> {
    let (model, walls) = (&s.model, &s.walls);
    let (x, m, w, nb, wall) = (&s.x, &s.m, &s.carried, &s.neighbours, &s.wall);
    s.exec.for_chunks(&mut s.rho_new, |start, rho| {
        physics::weighted_densities(model, disp, walls, start, nb, x, (m, w), wall, rho);
    });
    let rho0 = model.rest_density.as_f64();
    let rho = &s.rho_new;
    let sums = s.exec.map_chunks(rho.len(), |r| {
        r.map(|i| (rho0 - rho[i].as_f64()).abs()).sum::<f64>()
    });
    let n = rho.len().max(1) as f64;
    s.current.residual = sums.iter().sum::<f64>() / (rho0 * n);
    match s.first_bad_density(&s.rho_new) {
        Some(b) => Err(s.unstable(b)),
        None => Ok(()),
    }
}

/// Richardson's step `s_i += (rho0 - rho_i(s)) / rho0`.
fn update_weights<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let rho0 = s.model.rest_density;
    let rho = &s.rho_new;
    s.exec.for_chunks(&mut s.carried, |start, w| {
        for (k, w) in w.iter_mut().enumerate() {
            *w += (rho0 - rho[start + k]) / rho0;
        }
    });
    Ok(())
}

/// The relaxed densities (and their pressures) become the state; the step
/// takes the model's fixed dt (or its CFL bound `dt_max`).
fn commit<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    std::mem::swap(&mut s.rho, &mut s.rho_new);
    let eos = s.state_equation()?;
    let rho = &s.rho;
    s.exec.for_chunks(&mut s.p, |start, p| {
        for (k, p) in p.iter_mut().enumerate() {
            *p = eos.pressure(rho[start + k]);
        }
    });
    let dt = match s.model.time_step {
        TimeStepping::Fixed { dt } => dt,
        TimeStepping::Cfl { dt_max, .. } => dt_max,
    };
    s.current.dt = T::of(s.current.max_dt.map_or(dt, |m| m.min(dt)));
    s.current.vmax = s.max_speed(&s.v);
    s.current.outside = s.stats.particles_outside;
    s.book_step();
    Ok(())
}
