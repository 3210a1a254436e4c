//! Divergence-free SPH (Bender & Koschier 2015; 2017): an implicit
//! pressure solver, no equation of state.
//!
//! A step: neighbours, summed density, DFSPH's factors (the diagonal of the
//! pressure system, `dfsph/operator.rs`), the non-pressure forces, the time step
//! (CFL on velocity, forces and viscosity: no speed of sound), the
//! **divergence solve** (pressures that make the velocity field free of
//! divergence, `D v = 0`), the predicted velocities `v* = v + dt a`, the
//! **density solve** (pressures that bring the predicted density `rho* =
//! rho + dt D v*` back to `rho0`), then symplectic Euler's drift with the
//! corrected velocities, the guard and the stability checks, and the
//! commit (the state changes only then).
//!
//! Each solve is a linear complementarity problem in the stiffness `kappa
//! = p / rho^2 >= 0` (walls and neighbours push, never pull): `A kappa = b`
//! where `kappa > 0`, `A kappa >= b` (no compression left) where `kappa =
//! 0`. `linear_solver = "jacobi"` is the paper's relaxed Jacobi iteration,
//! projected onto `kappa >= 0` and accelerated by the Chebyshev
//! semi-iteration ([`CHEBYSHEV_RHO`]); the Krylov solvers (`dfsph/krylov.rs`) solve the
//! system on an active set. Both stop on the complementarity problem's
//! natural residual (`solve_error`: the compression left, `r = b - A
//! kappa > 0`, and the pressure still pushing particles that expand),
//! which with zero stiffnesses is the mean compression `mean(max(r_i, 0))
//! / rho0`, and start from the previous step's stiffnesses (warm start)
//! unless those start worse than zero. With tension (`[physics.pressure]
//! tension = true`) both solves are linear systems instead (no projection,
//! the error `mean |r_i| / rho0`), and in a box periodic on every axis
//! each source has its mass-weighted mean removed (`centre_source`). With
//! particle shifting the shifts are computed before the solves, and the
//! density solve (summed density) predicts the shifted positions.

pub(crate) mod krylov;
mod operator;

use super::{Iteration, Node, Scheme, work};
use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use crate::physics::{Terms, pair_sums, viscosity_acceleration};
use nalgebra::SVector;
use operator::Operator;
use sph_boundaries::WallModel;
use sph_core::model::{Dfsph, Model, SchemeKind};
use sph_core::scene::LinearSolver;
use sph_core::{Displace, OpenAxes, Real, SolveStats, SolverError};

/// The Jacobi iteration's relaxation is `omega = RELAXATION / lambda`,
/// `lambda` the largest eigenvalue of `diag(A)^-1 A` (the iteration
/// converges for `omega < 2 / lambda`; `lambda` grows with the neighbour
/// count: 5.5 for Wendland C2 at h = 4 dx in 2D, where the paper's
/// `omega = 1` diverges), estimated by power iteration on a vector carried
/// from step to step, in the norm where `diag(A)^-1 A` is symmetric (see
/// `norm_weight`), and never above [`MAX_OMEGA`].
///
/// Projected Jacobi is a projected gradient method with the diagonal as
/// its metric, and converges for any `omega lambda < 2` (`M A` is
/// symmetric). Its smooth modes (the eigenvalues near zero, which set the
/// sweep count) shrink by `1 - omega lambda_k` a sweep, so the sweeps
/// needed fall as `1 / RELAXATION`; the top mode's factor is `1 -
/// RELAXATION`. 1.8 leaves the estimate (a power iteration, from below)
/// 10 % of margin. On the 12,800-particle dam break the density solve's
/// sweeps fell from 10,017 (`RELAXATION = 1`) to 6,448 (1.5) and 5,209
/// (1.8), the run's wall time from 9.5 s to 6.8 s (BENCHMARKS.md).
pub const RELAXATION: f64 = 1.8;

/// The largest Jacobi relaxation taken (`lambda >= 1`: each unit vector's
/// Rayleigh quotient of `diag(A)^-1 A` is 1), also the relaxation before
/// any estimate.
pub const MAX_OMEGA: f64 = RELAXATION;

/// The spectral radius taken for the Chebyshev semi-iteration that
/// accelerates the Jacobi sweeps (Wang 2015, "A Chebyshev semi-iterative
/// approach for accelerating projective and position-based dynamics"):
/// iterate `k` blends the projected sweep `y` with the iterate before the
/// last, `kappa <- max(0, w_k (y - kappa_{k-1}) + kappa_{k-1})`, with `w_0
/// = 1`, `w_1 = 2 / (2 - rho^2)`, `w_{k+1} = 4 / (4 - rho^2 w_k)`
/// ([`chebyshev_weight`]).
///
/// The sweep's iteration matrix `I - omega diag(A)^-1 A` has real
/// eigenvalues in `(-1, 1)` (`omega lambda < 2`, [`RELAXATION`]); for any
/// of them the two-step iteration with a weight in `(0, 2)` contracts, so a
/// `rho` off the true radius costs speed, not convergence. The smooth
/// modes that set the sweep count lie near 1: on the 12,800-particle dam
/// break to t = 0.3 s (rayon f64, density summed) the solves took 8,556
/// sweeps plain, 4,692 at rho = 0.9, 4,515 at 0.95 and 4,129 at 0.98
/// (wall 11.5, 8.6, 8.4 and 9.5 s: the larger weights need more steps
/// where the active set changes); the 2D tank's pressure L2 stayed 0.62 %
/// (BENCHMARKS.md).
pub const CHEBYSHEV_RHO: f64 = 0.95;

/// The Chebyshev recurrence's steps beyond which its weight is taken as
/// settled (its error shrinks by `rho^2 w^2 / 4 = 0.52` a step at
/// [`CHEBYSHEV_RHO`]: below 1e-17 after 64), so that the GPU's pass,
/// which runs it from the iteration count, does a bounded loop.
pub const CHEBYSHEV_STEPS: u32 = 64;

/// The Chebyshev weight of Jacobi iteration `k` (0-based) of a solve.
#[must_use]
pub fn chebyshev_weight(k: u32) -> f64 {
    let rho2 = CHEBYSHEV_RHO * CHEBYSHEV_RHO;
    match k {
        0 => 1.0,
        _ => {
            let mut w = 2.0 / (2.0 - rho2);
            for _ in 1..k.min(CHEBYSHEV_STEPS) {
                w = 4.0 / (4.0 - rho2 * w);
            }
            w
        }
    }
}

/// The share of the last step's stiffnesses a solve starts from, where
/// its source compresses (`b_i > 0`; zero elsewhere), as SPlisHSPlasH's
/// DFSPH starts both solves (Bender & Koschier's reference code).
///
/// The full stiffnesses carried the operator's near-null modes (the
/// pressure patterns `A` barely sees: layers alternating near a free
/// surface, particle-to-particle scatter) from step to step, where no
/// sweep damps them. On hydrostatic-2d-dfsph (tolerances 1e-3) the full
/// warm start left the time-averaged pressure 7.8 % from hydrostatic
/// (L2), its particles' scatter 7.6 %, and the settled tank's energy
/// growing by 2.1e-4; half of it, zero where not compressed: L2 3.0 %,
/// scatter 2.2 %, energy +1.9e-6, for 43 % more sweeps there and 31 %
/// more on the 3,200-particle dam break (docs/validation.md).
pub const WARM_START: f64 = 0.5;

/// Power iterations of the first step's eigenvalue estimate; later steps
/// refine the carried vector by one each.
const FIRST_POWER_ITERATIONS: u32 = 20;

/// A solve whose error grows beyond this many times its start (and its
/// tolerance) has diverged: the step is `Unstable`.
const DIVERGED: f64 = 1e6;

/// Which of the two solves is under way (also its carried field: density
/// first, then divergence).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Solve {
    /// The constant-density solve.
    #[default]
    Density,
    /// The divergence-free solve.
    Divergence,
}

impl Solve {
    fn field(self) -> usize {
        match self {
            Solve::Density => 0,
            Solve::Divergence => 1,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Solve::Density => "density solve",
            Solve::Divergence => "divergence solve",
        }
    }
}

/// How one solve of the latest step went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveReport {
    /// The error with zero stiffnesses (the source alone).
    pub cold_error: f64,
    /// The error the solve started from: the warm start's, or the cold one
    /// where the warm start was worse (never above `cold_error`).
    pub start_error: f64,
    /// Whether the previous step's stiffnesses were the start.
    pub warm: bool,
    /// Iterations (Jacobi sweeps; Krylov iterations over every active-set
    /// pass).
    pub iterations: u32,
    /// The error reached.
    pub error: f64,
    /// Whether it reached the tolerance.
    pub converged: bool,
    /// Of the iterations, the projected Jacobi sweeps a Krylov solve
    /// finished with (0 for Jacobi itself, whose every iteration is one).
    pub jacobi_sweeps: u32,
}

impl SolveReport {
    /// As the step's statistics carry it.
    #[must_use]
    pub fn stats(&self) -> SolveStats {
        SolveStats {
            iterations: self.iterations,
            error: self.error,
            converged: self.converged,
        }
    }
}

/// DFSPH's per-step work arrays and the latest step's reports.
#[derive(Clone, Debug, Default)]
pub(crate) struct DfsphWork<T, const D: usize> {
    /// `A_ii / dt^2` per particle.
    pub diag: Vec<T>,
    /// The step's pair gradients ([`operator::density_and_factors`]).
    pub grads: Vec<Vec<SVector<T, D>>>,
    /// Each particle's total gradient `S_i` ([`operator::density_and_factors`]).
    pub total: Vec<SVector<T, D>>,
    /// The solve's source `b` (density units).
    pub source: Vec<T>,
    /// The solve's unknown, `kappa`.
    pub kappa: Vec<T>,
    /// `-(G kappa)`: the pressure accelerations of `kappa`.
    pub ap: Vec<SVector<T, D>>,
    /// The residual `b - A kappa`.
    pub r: Vec<T>,
    /// The solve under way.
    pub solve: Solve,
    /// The Jacobi relaxation of the step.
    pub omega: f64,
    /// The solve's error after its previous iteration, and how many
    /// iterations in a row raised it.
    pub previous: f64,
    pub rises: u32,
    /// The solve's lowest error yet, and its stiffnesses (the start's at
    /// worst): what a growing solve restarts from ([`guard`]) and what an
    /// unconverged one ends with ([`finish`]).
    pub best_error: f64,
    pub best: Vec<T>,
    /// The iteration the Chebyshev recurrence counts from: the solve's
    /// start, or its latest restart from the best iterate.
    pub chebyshev_from: u32,
    /// What the latest guarded iteration did: kept a new best, or
    /// restarted from the best (one more apply); and whether the latest
    /// finish restored the best (one more apply). For the work models.
    pub kept: bool,
    pub restarted: bool,
    pub restored: bool,
    /// The reports of the latest step: divergence, density.
    pub reports: [SolveReport; 2],
    /// The iterate before the latest Jacobi sweep (the Chebyshev
    /// semi-iteration's `kappa_{k-1}`).
    pub prev: Vec<T>,
    /// The summed densities of the step where the density is transported
    /// (the continuity equation): what [`SPARSE`] is tested on.
    pub summed: Vec<T>,
    /// What the latest Krylov solve did (its stage's work model).
    pub krylov: krylov::KrylovCounts,
    /// The power iterations (operator applies) the latest relaxation stage
    /// took (its work model).
    pub power_iterations: u32,
}

/// The tolerances of `model`'s DFSPH.
fn settings<T: Real, const D: usize>(model: &Model<T, D>) -> Dfsph {
    match model.scheme {
        SchemeKind::Dfsph(d) => d,
        // Unreachable through `for_model`; a harmless default.
        _ => Dfsph {
            max_density_error: 1e-3,
            max_divergence_error: 1e-3,
            max_iterations: 1000,
            linear_solver: LinearSolver::Jacobi,
            tension: false,
        },
    }
}

/// The DFSPH step for `model`.
pub(crate) fn scheme<T: Real, const D: usize, X: Executor>(
    model: &Model<T, D>,
) -> Scheme<CpuSolver<T, D, X>> {
    let cfg = settings(model);
    let mut nodes: Vec<Node<CpuSolver<T, D, X>>> = super::opening(Node::counted(
        "density and factors",
        density_and_factors,
        work::dfsph::density_and_factors,
    ));
    nodes.extend([
        Node::counted(
            "non-pressure forces",
            non_pressure_forces,
            work::dfsph::non_pressure_forces,
        ),
        Node::counted("time step", CpuSolver::time_step_stage, work::time_step),
    ]);
    // The shifts come before the density solve, which (summed density)
    // makes the shifted positions keep rho0.
    if model.shifting.is_some() {
        nodes.push(Node::counted(
            "shifting",
            super::wcsph::shifts,
            work::shifts,
        ));
    }
    // Every solver needs the relaxation: the Krylov solves finish with
    // Jacobi sweeps where their active set does not settle.
    nodes.push(Node::counted(
        "relaxation",
        relaxation,
        work::dfsph::relaxation,
    ));
    nodes.push(Node::counted(
        "divergence source",
        divergence_source,
        work::dfsph::source,
    ));
    nodes.push(solve_node(Solve::Divergence, cfg.max_divergence_error, cfg));
    nodes.push(Node::counted(
        "divergence finish",
        divergence_finish,
        work::dfsph::divergence_finish,
    ));
    nodes.push(Node::counted("predict", predict, work::dfsph::predict));
    nodes.push(Node::counted(
        "density source",
        density_source,
        work::dfsph::source,
    ));
    nodes.push(solve_node(Solve::Density, cfg.max_density_error, cfg));
    nodes.push(Node::counted(
        "density finish",
        density_finish,
        work::dfsph::density_finish,
    ));
    if model.density.continuity.is_some() {
        nodes.push(Node::counted(
            "transported density",
            transported_density,
            work::dfsph::transported_density,
        ));
    }
    if model.shifting.is_some() {
        nodes.push(Node::counted(
            "shift corrections",
            super::wcsph::shift_corrections,
            work::shift_corrections,
        ));
    }
    nodes.push(Node::counted("drift", super::wcsph::drift, work::drift));
    nodes.push(Node::counted("commit", commit, work::commit));
    Scheme {
        name: "dfsph",
        nodes,
    }
}

/// The iteration of one solve: Jacobi sweeps in the scheme layer's
/// iteration construct, or one stage that runs a Krylov solver.
fn solve_node<T: Real, const D: usize, X: Executor>(
    solve: Solve,
    tolerance: f64,
    cfg: Dfsph,
) -> Node<CpuSolver<T, D, X>> {
    match cfg.linear_solver {
        LinearSolver::Jacobi => Node::Iterate(Iteration {
            name: solve.name(),
            body: vec![
                Node::counted("update", jacobi_update, work::dfsph::update),
                Node::counted("apply", apply_stage, work::dfsph::apply_stage),
            ],
            residual: |s| s.current.residual,
            tolerance,
            max_iterations: cfg.max_iterations,
        }),
        LinearSolver::Bicgstab | LinearSolver::ConjugateGradient => {
            Node::counted(solve.name(), krylov::solve_stage, work::dfsph::krylov_solve)
        }
    }
}

/// Builds the [`Operator`] of solver `s` (after the factors stage: it
/// reads the step's pair gradients).
macro_rules! operator_of {
    ($s:expr) => {
        Operator {
            exec: &$s.exec,
            m: &$s.m,
            neighbours: &$s.neighbours,
            grads: &$s.dfsph.grads,
            total: &$s.dfsph.total,
        }
    };
}
pub(crate) use operator_of;

/// Runs `$f(s, disp)` with the domain's displacement (the minimum image on
/// periodic axes, plain differences otherwise), chosen once per stage.
macro_rules! with_displacement {
    ($s:expr, $f:expr) => {{
        let domain = $s.model.domain;
        if domain.is_periodic() {
            $f($s, &domain)
        } else {
            $f($s, OpenAxes)
        }
    }};
}

/// Stage: the summed density, the step's pair gradients and DFSPH's
/// factors, `A_ii / dt^2`, in one pass over the pairs
/// ([`operator::density_and_factors`]). With the continuity density the
/// step's density is the transported one, and the summed densities go to
/// `dfsph.summed`, for the divergence solve's test of particles short of
/// neighbours ([`SPARSE`]).
fn density_and_factors<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    fn run<T: Real, const D: usize, X: Executor, P: Displace<T, D>>(
        s: &mut CpuSolver<T, D, X>,
        disp: P,
    ) -> Result<(), SolverError> {
        let n = s.x.len();
        let continuity = s.model.density.continuity.is_some();
        if continuity {
            s.carry_density();
        }
        let work = &mut s.dfsph;
        work.diag.resize(n, T::zero());
        work.total.resize(n, SVector::zeros());
        work.source.resize(n, T::zero());
        work.kappa.resize(n, T::zero());
        work.prev.resize(n, T::zero());
        work.best.resize(n, T::zero());
        work.ap.resize(n, SVector::zeros());
        work.r.resize(n, T::zero());
        let rho = if continuity {
            work.summed.resize(n, T::zero());
            &mut work.summed
        } else {
            &mut s.rho_new
        };
        operator::density_and_factors(
            &s.exec,
            &s.model,
            &s.walls,
            disp,
            &s.x,
            &s.m,
            &s.neighbours,
            &s.wall,
            operator::FactorsOut {
                rho,
                grads: &mut work.grads,
                total: &mut work.total,
                diag: &mut work.diag,
            },
        );
        Ok(())
    }
    with_displacement!(s, run)
}

/// Stage: every acceleration but pressure's into `a`: Mueller viscosity,
/// gravity, penalty walls, the density map's hydrostatic wall term (the
/// part of the mirrored wall's pressure beyond the particle's own, Adami,
/// Hu & Adams 2012; its tangential share near a free surface scaled by the
/// latest density solve's pressure) and wall friction.
fn non_pressure_forces<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    fn run<T: Real, const D: usize, X: Executor, P: Displace<T, D>>(
        s: &mut CpuSolver<T, D, X>,
        disp: P,
    ) -> Result<(), SolverError> {
        let (m, rho) = (&s.m, &s.rho_new);
        s.exec.for_chunks(&mut s.volume, |start, vol| {
            for (k, v) in vol.iter_mut().enumerate() {
                *v = m[start + k] / rho[start + k];
            }
        });
        let (model, walls) = (&s.model, &s.walls);
        let state = crate::physics::force_state!(s);
        // The latest density solve's stiffnesses (carried field 0,
        // permuted with the particles): the pressure that scales the
        // hydrostatic wall term near a free surface.
        let (nb, wall, latest) = (&s.neighbours, &s.wall, &s.carried[..s.x.len()]);
        let terms = Terms {
            pressure: false,
            stiffness: false,
        };
        s.exec.for_chunks(&mut s.a, |start, out| {
            pair_sums(
                model,
                disp,
                start,
                out.len(),
                nb,
                &state,
                terms,
                |i, sums| {
                    let mut acc = SVector::<T, D>::zeros();
                    if let Some(visc) = &model.viscosity {
                        acc += viscosity_acceleration(visc, sums.viscosity, state.rho[i]);
                    }
                    if let Some(g) = &model.gravity {
                        acc += g;
                    }
                    if let Some(w) = wall.get(i).and_then(Option::as_ref) {
                        match walls.model {
                            WallModel::Penalty(_) => {
                                acc += walls.acceleration(w, T::zero(), state.rho[i]);
                            }
                            WallModel::DensityMap(_) => {
                                let rho = state.rho[i];
                                acc +=
                                    walls.hydrostatic_acceleration(w, latest[i] * rho * rho, rho);
                            }
                            WallModel::None => {}
                        }
                        if let Some(f) = walls.friction(w, &state.x[i], &state.v[i]) {
                            acc += f;
                        }
                        if let Some(f) = walls.no_slip(w, &state.x[i], &state.v[i], state.rho[i]) {
                            acc += f;
                        }
                    }
                    out[i - start] = acc;
                },
            );
        });
        Ok(())
    }
    with_displacement!(s, run)
}

/// Stage (Jacobi): the relaxation `omega` from the largest eigenvalue of
/// `diag(A)^-1 A`, by power iteration on the carried vector (field 2).
fn relaxation<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    fn run<T: Real, const D: usize, X: Executor>(
        s: &mut CpuSolver<T, D, X>,
    ) -> Result<(), SolverError> {
        let n = s.x.len();
        let field = 2 * n..3 * n;
        let first = s.stats.step == 0 || s.carried[field.clone()].iter().all(|&v| v == T::zero());
        if first {
            // A deterministic start with every mode in it.
            let id = &s.id;
            s.exec
                .for_chunks(&mut s.carried[field.clone()], |start, v| {
                    for (k, v) in v.iter_mut().enumerate() {
                        let h = id[start + k].wrapping_mul(2_654_435_761);
                        *v = T::of(f64::from(h >> 8) / f64::from(1u32 << 24) - 0.5);
                    }
                });
        }
        let mut lambda = 0.0;
        s.dfsph.source.fill(T::zero());
        s.dfsph.power_iterations = 0;
        for _ in 0..if first { FIRST_POWER_ITERATIONS } else { 1 } {
            s.dfsph.power_iterations += 1;
            s.dfsph.kappa.copy_from_slice(&s.carried[field.clone()]);
            // r = -dt^2 D(-G v)... with b = 0: r = -A v.
            s.current.dt = T::one();
            apply(s);
            let diag = &s.dfsph.diag;
            let r = &mut s.dfsph.r;
            s.exec.for_chunks(r, |start, r| {
                for (k, r) in r.iter_mut().enumerate() {
                    let d = diag[start + k];
                    *r = if d > T::zero() { -*r / d } else { T::zero() };
                }
            });
            // The norm of `M diag(A)`, in which `diag(A)^-1 A` is
            // symmetric (see `norm_weight`).
            let (m, diag) = (&s.m, &s.dfsph.diag);
            let norm2 = |v: &[T]| {
                s.exec
                    .map_chunks(v.len(), |range| {
                        range
                            .map(|i| norm_weight(m[i], diag[i]) * v[i].as_f64() * v[i].as_f64())
                            .sum::<f64>()
                    })
                    .iter()
                    .sum::<f64>()
                    .sqrt()
            };
            let (ny, nx) = (norm2(&s.dfsph.r), norm2(&s.dfsph.kappa));
            if !(ny > 0.0 && nx > 0.0 && ny.is_finite()) {
                break;
            }
            lambda = ny / nx;
            let scale = T::of(1.0 / ny);
            let y = &s.dfsph.r;
            s.exec
                .for_chunks(&mut s.carried[field.clone()], |start, v| {
                    for (k, v) in v.iter_mut().enumerate() {
                        *v = y[start + k] * scale;
                    }
                });
        }
        s.dfsph.omega = if lambda > 0.0 {
            (RELAXATION / lambda).min(MAX_OMEGA)
        } else {
            MAX_OMEGA
        };
        Ok(())
    }
    let dt = s.current.dt;
    let result = run(s);
    s.current.dt = dt;
    result
}

/// The weight of particle `i` in the power iteration's norm, `m_i
/// A_ii`: `M A = dt^2 G^T M G` is symmetric, so `diag(A)^-1 A` is
/// symmetric in the norm `|x|^2 = sum_i m_i A_ii x_i^2`, and there the
/// ratio `|diag(A)^-1 A x| / |x|` never exceeds its largest eigenvalue
/// (in the plain norm it can, without bound: a splash particle whose one
/// neighbour sits at the kernel's edge has a diagonal near zero, and one
/// power iteration's ratio reached 16,731 against the bulk's 5.5 on the
/// Lobovsky dam break, every particle's relaxation 3,000 times too small).
fn norm_weight<T: Real>(m: T, diag: T) -> f64 {
    (m.as_f64() * diag.as_f64()).max(0.0)
}

/// The solve's error: the complementarity problem's natural residual,
/// `mean |min(A_ii kappa_i, -r_i)| / rho0` (in chunk order): the
/// compression left (`r_i > 0`) and, where a particle already expands,
/// the pressure still pushing it (`kappa_i > 0`, `r_i < 0`). With zero
/// stiffnesses it is the mean compression, `mean(max(r_i, 0)) / rho0`.
///
/// With tension ([`Dfsph::tension`]) the system is linear and its natural
/// residual is `mean |r_i| / rho0`.
pub(super) fn solve_error<T: Real, const D: usize, X: Executor>(s: &CpuSolver<T, D, X>) -> f64 {
    let dt2 = (s.current.dt * s.current.dt).as_f64();
    let (r, kappa, diag) = (&s.dfsph.r, &s.dfsph.kappa, &s.dfsph.diag);
    let tension = settings(&s.model).tension;
    let sums = s.exec.map_chunks(r.len(), |range| {
        range
            .map(|i| {
                if tension {
                    return r[i].as_f64().abs();
                }
                let push = kappa[i].as_f64() * diag[i].as_f64() * dt2;
                push.min(-r[i].as_f64()).abs()
            })
            .sum::<f64>()
    });
    sums.iter().sum::<f64>() / (s.model.rest_density.as_f64() * r.len().max(1) as f64)
}

/// `mean(max(r_i, 0)) / rho0` (with `tension`, `mean |r_i| / rho0`: the
/// error of zero stiffnesses), summed in chunk order.
fn compression<T: Real, X: Executor>(exec: &X, r: &[T], rho0: f64, tension: bool) -> f64 {
    let sums = exec.map_chunks(r.len(), |range| {
        range
            .map(|i| {
                let r = r[i].as_f64();
                if tension { r.abs() } else { r.max(0.0) }
            })
            .sum::<f64>()
    });
    sums.iter().sum::<f64>() / (rho0 * r.len().max(1) as f64)
}

/// Stage: the divergence solve's source `b = dt D v`.
fn divergence_source<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    operator_of!(s).divergence(&s.v, &mut s.dfsph.source);
    // Particles short of neighbours (a free surface, a splash) are
    // left out of the divergence solve, as Bender & Koschier leave out
    // those with few neighbours: a pair of droplets closing in has a
    // tiny diagonal, and its stiffness blew them apart (the
    // 12,800-particle dam break's splash reached 3 km/s).
    let rho = if s.model.density.continuity.is_some() {
        &s.dfsph.summed
    } else {
        &s.rho_new
    };
    let sparse = s.model.rest_density * T::of(SPARSE);
    s.exec.for_chunks(&mut s.dfsph.source, |start, b| {
        for (k, b) in b.iter_mut().enumerate() {
            *b = if rho[start + k] < sparse {
                T::zero()
            } else {
                *b * dt
            };
        }
    });
    centre_source(s);
    // The divergence stiffness scales as 1 / dt: it is carried as
    // kappa dt.
    start(s, Solve::Divergence, T::one() / dt)
}

/// Stage: the density solve's source `b = rho* - rho0`, `rho* = rho + dt D
/// v*`; with [`Model::dfsph_source_shifted`](sph_core::model::Model::dfsph_source_shifted),
/// `rho* = rho + dt D (v* + dr / dt)`: the density the shifted positions
/// will sum to (the drift adds each particle's shift `dr` to `v dt`), so
/// that the solve holds those at rho0.
fn density_source<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    if s.model.dfsph_source_shifted() {
        // The moved velocity `v* + dr / dt`, in the accelerations' array,
        // which the solve's start overwrites.
        let (v, shift, inv_dt) = (&s.v_new, &s.shift, T::one() / dt);
        s.exec.for_chunks(&mut s.dfsph.ap, |start, out| {
            for (k, u) in out.iter_mut().enumerate() {
                let i = start + k;
                *u = v[i] + shift[i].dr * inv_dt;
            }
        });
        operator_of!(s).divergence(&s.dfsph.ap, &mut s.dfsph.source);
    } else {
        operator_of!(s).divergence(&s.v_new, &mut s.dfsph.source);
    }
    let (rho, rho0) = (&s.rho_new, s.model.rest_density);
    s.exec.for_chunks(&mut s.dfsph.source, |start, b| {
        for (k, b) in b.iter_mut().enumerate() {
            *b = rho[start + k] + dt * *b - rho0;
        }
    });
    centre_source(s);
    start(s, Solve::Density, T::one())
}

/// With [`Model::dfsph_source_centred`](sph_core::model::Model::dfsph_source_centred):
/// the source's mass-weighted mean removed, `b_i -= sum_j m_j b_j / sum_j
/// m_j` (the sums in chunk order).
fn centre_source<T: Real, const D: usize, X: Executor>(s: &mut CpuSolver<T, D, X>) {
    if !s.model.dfsph_source_centred() {
        return;
    }
    let (m, b) = (&s.m, &s.dfsph.source);
    let sums = s.exec.map_chunks(b.len(), |range| {
        range.fold((0.0f64, 0.0f64), |(mb, mm), i| {
            (mb + m[i].as_f64() * b[i].as_f64(), mm + m[i].as_f64())
        })
    });
    let (mb, mm) = sums
        .iter()
        .fold((0.0, 0.0), |(a, c), &(x, y)| (a + x, c + y));
    if mm <= 0.0 {
        return;
    }
    let mean = T::of(mb / mm);
    s.exec.for_chunks(&mut s.dfsph.source, |_, b| {
        for b in b {
            *b -= mean;
        }
    });
}

/// Starts `solve`: the warm start (the carried stiffnesses times `scale`
/// and [`WARM_START`], zero where the source does not compress) or zero,
/// whichever leaves the smaller error; sets the residual.
fn start<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
    solve: Solve,
    scale: T,
) -> Result<(), SolverError> {
    let n = s.x.len();
    let rho0 = s.model.rest_density.as_f64();
    s.dfsph.solve = solve;
    let tension = settings(&s.model).tension;
    let cold = compression(&s.exec, &s.dfsph.source, rho0, tension);
    let carried = &s.carried[solve.field() * n..(solve.field() + 1) * n];
    let (source, scale) = (&s.dfsph.source, scale * T::of(WARM_START));
    s.exec.for_chunks(&mut s.dfsph.kappa, |start, k| {
        for (q, k) in k.iter_mut().enumerate() {
            *k = if tension || source[start + q] > T::zero() {
                carried[start + q] * scale
            } else {
                T::zero()
            };
        }
    });
    let warm_error = if has_carried(s, solve) {
        apply(s);
        Some(solve_error(s))
    } else {
        None
    };
    let (warm, start_error) = match warm_error {
        Some(e) if e <= cold => (true, e),
        _ => {
            s.dfsph.kappa.fill(T::zero());
            s.dfsph.ap.fill(SVector::zeros());
            s.dfsph.r.clone_from(&s.dfsph.source);
            (false, cold)
        }
    };
    s.current.residual = start_error;
    s.dfsph.previous = start_error;
    s.dfsph.rises = 0;
    s.dfsph.chebyshev_from = 0;
    keep_best(s, start_error);
    s.dfsph.reports[report_slot(solve)] = SolveReport {
        cold_error: cold,
        start_error,
        warm,
        error: start_error,
        ..SolveReport::default()
    };
    Ok(())
}

/// Whether `solve` has carried stiffnesses from the previous step (any
/// not zero): then its start applies the warm start.
pub(crate) fn has_carried<T: Real, const D: usize, X: Executor>(
    s: &CpuSolver<T, D, X>,
    solve: Solve,
) -> bool {
    let n = s.x.len();
    s.carried[solve.field() * n..(solve.field() + 1) * n]
        .iter()
        .any(|&k| k != T::zero())
}

pub(crate) fn report_slot(solve: Solve) -> usize {
    match solve {
        Solve::Divergence => 0,
        Solve::Density => 1,
    }
}

/// `ap = -G kappa` and `r = b - A kappa = b + dt^2 D ap`.
fn apply<T: Real, const D: usize, X: Executor>(s: &mut CpuSolver<T, D, X>) {
    let dt2 = s.current.dt * s.current.dt;
    let op = operator_of!(s);
    op.accelerations(&s.dfsph.kappa, &mut s.dfsph.ap);
    op.affine_divergence(&s.dfsph.ap, &s.dfsph.source, dt2, &mut s.dfsph.r);
}

/// Jacobi stage: the projected sweep `y_i = max(0, kappa_i + omega r_i /
/// A_ii)`, accelerated by the Chebyshev semi-iteration
/// ([`CHEBYSHEV_RHO`]) from the solve's iteration count.
fn jacobi_update<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let k = s.dfsph.reports[report_slot(s.dfsph.solve)].iterations;
    sweep(s, chebyshev_weight(k - s.dfsph.chebyshev_from.min(k)));
    Ok(())
}

/// One projected Jacobi sweep blended by weight `w` with the iterate
/// before the last: `kappa_i <- max(0, w (y_i - prev_i) + prev_i)`, `prev
/// <- kappa`; `w = 1` is the plain sweep (`kappa <- y`, exactly), which the
/// Krylov solves finish with.
pub(super) fn sweep<T: Real, const D: usize, X: Executor>(s: &mut CpuSolver<T, D, X>, w: f64) {
    let dt2 = s.current.dt * s.current.dt;
    let omega = T::of(s.dfsph.omega);
    let plain = w == 1.0;
    let w = T::of(w);
    // The projection onto kappa >= 0; with tension, none (a lower bound of
    // minus infinity).
    let floor = if settings(&s.model).tension {
        T::of(f64::NEG_INFINITY)
    } else {
        T::zero()
    };
    let (diag, r) = (&s.dfsph.diag, &s.dfsph.r);
    s.exec.for_chunks2(
        &mut s.dfsph.kappa,
        &mut s.dfsph.prev,
        |start, kappa, prev| {
            for (k, (kappa, prev)) in kappa.iter_mut().zip(prev.iter_mut()).enumerate() {
                let i = start + k;
                let a = diag[i] * dt2;
                let y = if a > T::zero() {
                    (*kappa + omega * r[i] / a).max(floor)
                } else {
                    T::zero()
                };
                let next = if plain {
                    y
                } else {
                    (w * (y - *prev) + *prev).max(floor)
                };
                *prev = *kappa;
                *kappa = next;
            }
        },
    );
}

/// Jacobi stage: the residual of the updated stiffnesses, and the solve's
/// error; a diverging solve is `Unstable`.
fn apply_stage<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    apply(s);
    let error = guard(s, solve_error(s));
    watch_growth(s, error);
    s.current.residual = error;
    let slot = report_slot(s.dfsph.solve);
    let report = &mut s.dfsph.reports[slot];
    report.iterations += 1;
    report.error = error;
    check_diverged(s, error)
}

/// Keeps the stiffnesses under way, of error `error`, as the solve's best.
fn keep_best<T: Real, const D: usize, X: Executor>(s: &mut CpuSolver<T, D, X>, error: f64) {
    let work = &mut s.dfsph;
    work.best_error = error;
    let kappa = &work.kappa;
    s.exec.for_chunks(&mut work.best, |start, b| {
        b.copy_from_slice(&kappa[start..start + b.len()]);
    });
}

/// Takes the solve's best stiffnesses back and applies them (`ap`, `r`).
fn restore_best<T: Real, const D: usize, X: Executor>(s: &mut CpuSolver<T, D, X>) {
    let work = &mut s.dfsph;
    work.kappa.clone_from(&work.best);
    apply(s);
}

/// Guards a sweep's iterate of error `error` against growth: keeps it
/// where it is the solve's best; where its error is finite but beyond
/// [`GROWN`] times the best, restarts from the best (its stiffnesses
/// applied again), at half the relaxation and with the Chebyshev
/// recurrence from its first weight. Returns the error of the iterate now
/// held. A non-finite error is left to [`check_diverged`].
///
/// The rises of [`watch_growth`] catch a mode that grows steadily; an
/// iterate can also grow tenfold in two or three sweeps, where the flow's
/// impact changes the operator faster than the one power iteration a step
/// follows it, or the active set changes under the Chebyshev weights.
/// Without the guard, the Lobovsky dam break at H/80
/// (dam-break-lobovsky-dfsph with 160 x 80 particles, rayon f64) failed
/// at step 882 (its density solve's error grown to 1.3e3), and at H/40
/// the error of a solve stopped at its most iterations was carried into
/// the next step, which diverged. With it both run to their end: 52
/// restarts in 1,277 steps at H/40, 258 in 2,067 at H/80, 25 in 1,501
/// on bowl-3d-dfsph; none on dam-break-2d-dfsph or hydrostatic-2d-dfsph,
/// one on taylor-green-2d-dfsph. The GPU's check pass decides alike and
/// its guard pass copies (`shaders/dfsph/guard.wgsl`).
pub(super) fn guard<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
    error: f64,
) -> f64 {
    s.dfsph.kept = false;
    s.dfsph.restarted = false;
    if error < s.dfsph.best_error {
        keep_best(s, error);
        s.dfsph.kept = true;
        return error;
    }
    if !error.is_finite() || error <= GROWN * s.dfsph.best_error {
        return error;
    }
    let work = &mut s.dfsph;
    work.prev.clone_from(&work.best);
    work.omega *= 0.5;
    work.chebyshev_from = work.reports[report_slot(work.solve)].iterations + 1;
    work.rises = 0;
    work.restarted = true;
    restore_best(s);
    let error = solve_error(s);
    s.dfsph.previous = error;
    error
}

/// An iterate whose error is this many times the solve's best restarts it
/// from the best (the guard of each Jacobi iterate).
pub const GROWN: f64 = 10.0;

/// Halves the Jacobi relaxation when the error has risen [`RISES`]
/// iterations in a row: the eigenvalue estimate behind it is one power
/// iteration per step behind a flow that changes its neighbourhoods fast
/// (an impact), and an estimate short of the largest eigenvalue lets its
/// mode grow (the 12,800-particle dam break diverged at its wall impact).
pub(super) fn watch_growth<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
    error: f64,
) {
    let work = &mut s.dfsph;
    work.rises = if error > work.previous {
        work.rises + 1
    } else {
        0
    };
    work.previous = error;
    if work.rises >= RISES {
        work.omega *= 0.5;
        work.rises = 0;
    }
}

/// Below this share of the rest density a particle is short of
/// neighbours and takes no part in the divergence solve.
pub const SPARSE: f64 = 0.9;

/// Iterations in a row of a rising error after which the Jacobi
/// relaxation is halved.
const RISES: u32 = 10;

/// `Unstable` where the solve's error is not finite or has grown far
/// beyond its start.
fn check_diverged<T: Real, const D: usize, X: Executor>(
    s: &CpuSolver<T, D, X>,
    error: f64,
) -> Result<(), SolverError> {
    let report = &s.dfsph.reports[report_slot(s.dfsph.solve)];
    let tolerance = tolerance(&settings(&s.model), s.dfsph.solve);
    if error.is_finite() && error <= DIVERGED * report.start_error.max(tolerance) {
        return Ok(());
    }
    let worst = (0..s.dfsph.r.len())
        .max_by(|&a, &b| s.dfsph.r[a].as_f64().total_cmp(&s.dfsph.r[b].as_f64()))
        .unwrap_or(0);
    Err(SolverError::Unstable {
        step: s.current.number,
        particle: s.id.get(worst).copied().unwrap_or(0) as usize,
        quantity: match s.dfsph.solve {
            Solve::Density => "density solve (diverged)",
            Solve::Divergence => "divergence solve (diverged)",
        },
        value: error,
    })
}

/// A solve's tolerance.
fn tolerance(cfg: &Dfsph, solve: Solve) -> f64 {
    match solve {
        Solve::Density => cfg.max_density_error,
        Solve::Divergence => cfg.max_divergence_error,
    }
}

/// Closes the solve under way: the best iterate restored where the solve
/// stopped short of its tolerance on a worse one, its report, and its
/// stiffnesses carried (times `scale`) to the next step.
fn finish<T: Real, const D: usize, X: Executor>(s: &mut CpuSolver<T, D, X>, scale: T) {
    let n = s.x.len();
    let solve = s.dfsph.solve;
    let tol = tolerance(&settings(&s.model), solve);
    // Only a solve that ends short of its tolerance: a converged one ends
    // on its last iterate (within the tolerance, whichever is lower), so
    // that no rounding of a converged error decides its stiffnesses.
    s.dfsph.restored = s.current.residual > tol && s.dfsph.best_error < s.current.residual;
    if s.dfsph.restored {
        restore_best(s);
        s.current.residual = s.dfsph.best_error;
    }
    let report = &mut s.dfsph.reports[report_slot(solve)];
    report.error = s.current.residual;
    report.converged = report.error <= tol;
    let kappa = &s.dfsph.kappa;
    let field = &mut s.carried[solve.field() * n..(solve.field() + 1) * n];
    s.exec.for_chunks(field, |start, c| {
        for (k, c) in c.iter_mut().enumerate() {
            *c = kappa[start + k] * scale;
        }
    });
}

/// Stage: the divergence-free velocities `v + dt ap` into `v_new`.
fn divergence_finish<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    finish(s, dt);
    let (v, ap) = (&s.v, &s.dfsph.ap);
    s.exec.for_chunks(&mut s.v_new, |start, out| {
        for (k, vn) in out.iter_mut().enumerate() {
            *vn = v[start + k] + ap[start + k] * dt;
        }
    });
    Ok(())
}

/// Stage: `v* = v + dt a` (the non-pressure forces), relaxed while the
/// scene's damping lasts.
fn predict<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    let relax = match s.model.damping {
        Some(d) if s.time < d.until => T::of(1.0 / (1.0 + d.rate * dt.as_f64())),
        _ => T::one(),
    };
    let a = &s.a;
    s.exec.for_chunks(&mut s.v_new, |start, out| {
        for (k, vn) in out.iter_mut().enumerate() {
            *vn = (*vn + a[start + k] * dt) * relax;
        }
    });
    Ok(())
}

/// Stage: the corrected velocities `v* + dt ap`, and the pressures the
/// step reports: `p = (kappa + kappa_div) rho^2`, both solves' (each
/// pushes over the step's dt at its positions).
fn density_finish<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    finish(s, T::one());
    let ap = &s.dfsph.ap;
    s.exec.for_chunks(&mut s.v_new, |start, out| {
        for (k, vn) in out.iter_mut().enumerate() {
            *vn += ap[start + k] * dt;
        }
    });
    // Both solves push within the step, at its positions and over its
    // dt: the pressure that acted is their stiffnesses' sum (the
    // divergence solve's carried as kappa dt).
    let n = s.x.len();
    let (kappa, rho) = (&s.dfsph.kappa, &s.rho_new);
    let divergence = &s.carried[n..2 * n];
    s.exec.for_chunks(&mut s.p_new, |start, p| {
        for (k, p) in p.iter_mut().enumerate() {
            let i = start + k;
            *p = (kappa[i] + divergence[i] / dt) * rho[i] * rho[i];
        }
    });
    Ok(())
}

/// Stage, with the continuity density: the density transported over the
/// step by the pressure system's own divergence, `rho^{n+1} = rho^n + dt D
/// v^{n+1}` (the operator at the step's positions, walls included), into
/// `rho_next`. It is the density solve's prediction `rho*` with the
/// corrected velocities: within the solve's tolerance of `rho0` wherever
/// the step compressed, and a free surface keeps the density it arrived
/// with instead of summing short of its missing neighbours.
fn transported_density<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    let dt = s.current.dt;
    operator_of!(s).divergence(&s.v_new, &mut s.dfsph.source);
    let (rho, rate) = (&s.rho_new, &s.dfsph.source);
    s.rho_next.resize(rho.len(), T::zero());
    s.exec.for_chunks(&mut s.rho_next, |start, out| {
        for (k, r) in out.iter_mut().enumerate() {
            *r = rho[start + k] + dt * rate[start + k];
        }
    });
    Ok(())
}

/// Stage: the step's state becomes the solver's: positions, velocities,
/// the densities (summed at the step's start, or transported to its end)
/// and the pressures that acted.
fn commit<T: Real, const D: usize, X: Executor>(
    s: &mut CpuSolver<T, D, X>,
) -> Result<(), SolverError> {
    if s.model.density.continuity.is_none() {
        return super::wcsph::commit(s);
    }
    std::mem::swap(&mut s.x, &mut s.x_new);
    std::mem::swap(&mut s.v, &mut s.v_new);
    std::mem::swap(&mut s.rho, &mut s.rho_next);
    std::mem::swap(&mut s.p, &mut s.p_new);
    s.book_step();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Serial;

    /// A 20 x 10 DFSPH tank after its step's factors and time step.
    fn prepared() -> CpuSolver<f64, 2, Serial> {
        prepared_from(&sph_test_support::scenes::small_dfsph_tank())
    }

    /// [`prepared`] for `scene`.
    fn prepared_from(scene: &sph_core::scene::Scene) -> CpuSolver<f64, 2, Serial> {
        let mut s =
            CpuSolver::<f64, 2, Serial>::new(scene, Serial).unwrap_or_else(|e| panic!("{e}"));
        s.current.number = 1;
        s.neighbour_stage();
        for stage in [
            density_and_factors,
            non_pressure_forces,
            CpuSolver::time_step_stage,
        ] {
            stage(&mut s).unwrap_or_else(|e| panic!("{e}"));
        }
        s
    }

    /// Column `j` of `A`: `A e_j`.
    fn column(s: &mut CpuSolver<f64, 2, Serial>, j: usize) -> Vec<f64> {
        s.dfsph.source.fill(0.0);
        s.dfsph.kappa.fill(0.0);
        s.dfsph.kappa[j] = 1.0;
        apply(s);
        s.dfsph.r.iter().map(|r| -r).collect()
    }

    #[test]
    fn the_moved_particles_sum_to_the_predicted_density() {
        // The solve's linear model: the density the step's move produces,
        // summed afresh, is the predicted `rho0 + r` (to the model's
        // linearisation in dt), less the mirror's share at the walls: the
        // model's wall closes in at twice the particle's speed
        // (operator::WALL_MIRROR), the density map's share once.
        let mut s = prepared();
        run_until(&mut s, "density finish");
        let dt = s.current.dt;
        let mirror_extra: Vec<f64> = (0..s.x.len())
            .map(|i| {
                s.walls.sample(&s.x[i]).map_or(0.0, |w| {
                    (operator::WALL_MIRROR - 1.0) * dt * s.walls.density_rate(&w, &s.v_new[i])
                })
            })
            .collect();
        // The mirror's share (0.8 kg/m^3 at most here) is well above the
        // bound below: without it the contract fails.
        let largest = mirror_extra.iter().fold(0.0f64, |m, e| m.max(e.abs()));
        assert!(largest > 0.1, "the walls take part: {largest:e}");
        let predicted: Vec<f64> = (0..s.x.len())
            .map(|i| 1000.0 + s.dfsph.r[i] - mirror_extra[i])
            .collect();
        let moved: Vec<_> = s.x.iter().zip(&s.v_new).map(|(x, v)| x + v * dt).collect();
        s.x = moved;
        s.neighbour_stage();
        s.density_stage();
        let worst = s
            .rho_new
            .iter()
            .zip(&predicted)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= 0.01,
            "worst |rho - predicted| {worst:.3e} kg/m^3 (mirror {largest:.3e})"
        );
    }

    #[test]
    fn with_shifting_the_shifted_particles_sum_to_the_predicted_density() {
        // Particle shifting with the summed density: the density solve
        // predicts the density of the positions the drift will make, `x + v
        // dt + dr`, so the shifted particles, summed afresh, sit at the
        // predicted `rho0 + r` (less the mirror's share, as above, under
        // `v + dr / dt`). The tank's free surface is where the lattice's
        // concentration falls and the shifts are long. The model is linear
        // in the displacement: A = 0.5 keeps the shifts below 0.01 dx,
        // where its error is the drift's (2.3e-3 kg/m^3); at A = 4 (0.08
        // dx) it is 0.45 kg/m^3, against 23.5 without the shifts.
        let mut scene = sph_test_support::scenes::small_dfsph_tank();
        scene.physics.shifting = Some(sph_core::scene::ShiftingSpec::Lind { coefficient: 0.5 });
        let mut s =
            CpuSolver::<f64, 2, Serial>::new(&scene, Serial).unwrap_or_else(|e| panic!("{e}"));
        // The shifts scale with the flow's largest speed: the tank falls
        // from rest for a few steps first.
        for _ in 0..5 {
            sph_core::Solver::step(&mut s).unwrap_or_else(|e| panic!("{e}"));
        }
        run_until(&mut s, "density finish");
        let dt = s.current.dt;
        let n = s.x.len();
        let longest = s.shift.iter().fold(0.0f64, |m, sh| m.max(sh.dr.norm()));
        assert!(
            longest > 1e-4 * scene.fluid[0].spacing,
            "shifts {longest:e} m"
        );
        let moved_by = |with_shift: bool| -> Vec<nalgebra::Vector2<f64>> {
            (0..n)
                .map(|i| {
                    let dr = if with_shift {
                        s.shift[i].dr
                    } else {
                        nalgebra::Vector2::zeros()
                    };
                    s.x[i] + s.v_new[i] * dt + dr
                })
                .collect()
        };
        let predicted: Vec<f64> = (0..n)
            .map(|i| {
                let u = s.v_new[i] + s.shift[i].dr / dt;
                let mirror = s.walls.sample(&s.x[i]).map_or(0.0, |w| {
                    (operator::WALL_MIRROR - 1.0) * dt * s.walls.density_rate(&w, &u)
                });
                1000.0 + s.dfsph.r[i] - mirror
            })
            .collect();
        let moved = [moved_by(true), moved_by(false)];
        let mut worst = [0.0f64; 2];
        for (k, x) in moved.into_iter().enumerate() {
            s.x = x;
            s.neighbour_stage();
            s.density_stage();
            worst[k] = s
                .rho_new
                .iter()
                .zip(&predicted)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
        }
        assert!(
            worst[0] <= 0.01,
            "worst |rho - predicted| {:.3e} kg/m^3 (longest shift {longest:.3e} m)",
            worst[0]
        );
        // The shifts' share is well above the bound: without them the
        // contract fails (3.2 kg/m^3).
        assert!(worst[1] > 1.0, "without the shifts {:.3e} kg/m^3", worst[1]);
    }

    #[test]
    fn the_relaxation_estimate_is_the_largest_eigenvalue() {
        // 300 power iterations against the relaxation stage's estimate
        // (omega = RELAXATION / lambda_max of diag(A)^-1 A), well above 2
        // at h = 4 dx, where the paper's omega = 1 diverges. Within 5 %,
        // so that omega lambda_max stays below 1.89 (convergence needs 2).
        let mut s = prepared();
        let dt2 = s.current.dt * s.current.dt;
        let n = s.x.len();
        let mut x: Vec<f64> = (0..n).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect();
        let mut lambda = 0.0;
        for _ in 0..300 {
            s.dfsph.source.fill(0.0);
            s.dfsph.kappa.clone_from(&x);
            apply(&mut s);
            let y: Vec<f64> = (0..n)
                .map(|i| -s.dfsph.r[i] / (dt2 * s.dfsph.diag[i]))
                .collect();
            let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
            let xn = x.iter().map(|v| v * v).sum::<f64>().sqrt();
            lambda = norm / xn;
            x = y.iter().map(|v| v / norm).collect();
        }
        assert!(lambda > 2.0 && lambda < 20.0, "lambda_max = {lambda}");
        relaxation(&mut s).unwrap_or_else(|e| panic!("{e}"));
        let estimate = RELAXATION / s.dfsph.omega;
        assert!(
            (estimate - lambda).abs() <= 0.05 * lambda,
            "estimated {estimate}, power iteration {lambda}"
        );
    }

    #[test]
    fn one_power_iteration_never_overestimates_the_largest_eigenvalue() {
        // A splash particle above the tank whose one neighbour, the top
        // particle below it, sits at 0.999 h: its diagonal A_ii is near
        // zero (the kernel's gradient vanishes at the support's edge), so
        // diag(A)^-1 A has entries of 1e9 in its row. The matrix is
        // symmetric in the norm of M diag(A), where one power iteration's
        // ratio is at most lambda_max from any vector (to 1e-9); in the
        // plain norm the same step, from a vector with every mode in it,
        // estimated 2.2e7, 4e6 times lambda_max = 5.37.
        let mut scene = sph_test_support::scenes::small_dfsph_tank();
        let (dx, h) = (scene.fluid[0].spacing, scene.physics.smoothing_length);
        let mut lone = scene.fluid[0].clone();
        lone.counts = vec![1, 1];
        lone.origin = vec![10.5 * dx, 9.5 * dx + 0.999 * h];
        scene.fluid.push(lone);
        // The tank's lid well out of its reach (the wall's share would
        // give it a diagonal of its own).
        scene.boundary.geometry = sph_core::geometry::SdfSpec::InsideBox {
            center: vec![0.5, 0.8],
            half_extents: vec![0.5, 0.8],
        };
        let mut s = prepared_from(&scene);
        let n = s.x.len();
        let top = nalgebra::Vector2::new(10.5 * dx, 9.5 * dx + 0.999 * h);
        let i = (0..n)
            .find(|&k| (s.x[k] - top).norm() < 1e-12)
            .unwrap_or_else(|| panic!("the lone particle"));
        assert_eq!(s.neighbours.of(i).len(), 2, "itself and the one below");
        // lambda_max of the symmetric W^-1/2 (M A) W^-1/2, W = diag(M A).
        let columns: Vec<Vec<f64>> = (0..n).map(|j| column(&mut s, j)).collect();
        let b = nalgebra::DMatrix::from_fn(n, n, |r, c| s.m[r] * columns[c][r]);
        let asymmetry = (&b - b.transpose()).amax() / b.amax();
        assert!(asymmetry < 1e-12, "M A asymmetric by {asymmetry:e}");
        let w: Vec<f64> = (0..n).map(|k| b[(k, k)]).collect();
        let scaled = nalgebra::DMatrix::from_fn(n, n, |r, c| b[(r, c)] / (w[r] * w[c]).sqrt());
        let lambda_max = scaled.symmetric_eigenvalues().max();
        let wmax = w.iter().fold(0.0f64, |a, &b| a.max(b));
        assert!(
            w[i] < 1e-9 * wmax,
            "the lone diagonal {:e} of {wmax:e}",
            w[i]
        );

        s.stats.step = 1;
        for (k, c) in s.carried[2 * n..].iter_mut().enumerate() {
            *c = ((k * 7919) % 13) as f64 - 6.0;
        }
        relaxation(&mut s).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.dfsph.power_iterations, 1);
        let estimate = RELAXATION / s.dfsph.omega;
        assert!(
            estimate <= lambda_max * (1.0 + 1e-9),
            "estimated {estimate:e}, lambda_max {lambda_max}"
        );
        assert!(estimate > 1.0, "estimated {estimate}");
    }

    /// Runs the step's stages of `s` up to (and with) `last`, each solve
    /// to its tolerance.
    fn run_until(s: &mut CpuSolver<f64, 2, Serial>, last: &str) {
        let scheme = std::sync::Arc::clone(&s.scheme);
        s.current.number = s.stats.step + 1;
        s.dfsph.reports = [SolveReport::default(); 2];
        for node in &scheme.nodes {
            match node {
                Node::Stage(st) => {
                    (st.run)(s).unwrap_or_else(|e| panic!("{e}"));
                    if st.name == last {
                        return;
                    }
                }
                Node::Iterate(it) => {
                    for _ in 0..it.max_iterations {
                        for b in &it.body {
                            if let Node::Stage(st) = b {
                                (st.run)(s).unwrap_or_else(|e| panic!("{e}"));
                            }
                        }
                        if (it.residual)(s) <= it.tolerance {
                            break;
                        }
                    }
                }
            }
        }
    }

    /// `(D u)_i` by brute force over every pair within h (no neighbour
    /// list), with the mirrored walls' rate (operator::WALL_MIRROR times
    /// the density map's).
    fn divergence_by_brute_force(s: &CpuSolver<f64, 2, Serial>, u: &[SVector<f64, 2>]) -> Vec<f64> {
        use sph_core::kernels::Kernel;
        let kernel = &s.model.density.kernel;
        (0..s.x.len())
            .map(|i| {
                let mut rate = 0.0;
                for j in 0..s.x.len() {
                    let r = s.x[i] - s.x[j];
                    if j != i && r.norm() < s.model.h {
                        rate += s.m[j] * (u[i] - u[j]).dot(&kernel.grad_w(&r));
                    }
                }
                if let Some(w) = s.walls.sample(&s.x[i]) {
                    rate += operator::WALL_MIRROR * s.walls.density_rate(&w, &u[i]);
                }
                rate
            })
            .collect()
    }

    #[test]
    fn the_divergence_solve_leaves_no_compressing_velocity() {
        let mut s = prepared();
        // A velocity field that compresses: every particle towards the
        // tank's centre line.
        for k in 0..s.x.len() {
            s.v[k] = SVector::<f64, 2>::new(0.5 - s.x[k][0], 0.0) * 4.0;
        }
        run_until(&mut s, "divergence finish");
        let tol = settings(&s.model).max_divergence_error;
        let dt = s.current.dt;
        let rate = divergence_by_brute_force(&s, &s.v_new);
        let before = divergence_by_brute_force(&s, &s.v);
        // Over the particles the solve covers (not those short of
        // neighbours, SPARSE), the mean is taken over all particles.
        let covered: Vec<bool> = s.rho_new.iter().map(|&r| r >= SPARSE * 1000.0).collect();
        assert!(covered.iter().filter(|&&c| c).count() > s.x.len() / 2);
        let mean = |r: &[f64]| {
            r.iter()
                .zip(&covered)
                .filter(|(_, c)| **c)
                .map(|(r, _)| (dt * r).max(0.0))
                .sum::<f64>()
                / (1000.0 * r.len() as f64)
        };
        assert!(
            mean(&before) > 5.0 * tol,
            "the field compresses: {:.2e}",
            mean(&before)
        );
        assert!(
            mean(&rate) <= tol,
            "left {:.2e} per step, tolerance {tol:e}",
            mean(&rate)
        );
        assert!(s.dfsph.reports[0].converged);
    }

    #[test]
    fn the_chebyshev_weights_stay_where_the_iteration_contracts() {
        // w_0 = 1, w_1 = 2 / (2 - rho^2), then falling to the limit 2 / (1
        // + sqrt(1 - rho^2)), all inside (1, 2), where the two-step iteration
        // contracts for every sweep eigenvalue in (-1, 1); settled (the
        // bounded loop the GPU runs) by CHEBYSHEV_STEPS.
        let rho2 = CHEBYSHEV_RHO * CHEBYSHEV_RHO;
        let limit = 2.0 / (1.0 + (1.0 - rho2).sqrt());
        assert!(limit > 1.0 && limit < 2.0);
        assert_eq!(chebyshev_weight(0), 1.0);
        assert!((chebyshev_weight(1) - 2.0 / (2.0 - rho2)).abs() < 1e-15);
        for k in 1..CHEBYSHEV_STEPS + 4 {
            let (w, next) = (chebyshev_weight(k), chebyshev_weight(k + 1));
            assert!(
                w < 2.0 && w >= next && next > limit - 1e-15,
                "{k}: {w} {next}"
            );
        }
        assert!((chebyshev_weight(CHEBYSHEV_STEPS) - limit).abs() < 1e-12);
        assert_eq!(
            chebyshev_weight(CHEBYSHEV_STEPS),
            chebyshev_weight(10 * CHEBYSHEV_STEPS)
        );
    }

    #[test]
    fn a_solve_whose_relaxation_is_too_large_restarts_from_its_best() {
        // The tank's first density solve at four times the estimated
        // relaxation (omega lambda about 7, where a sweep converges below
        // 2): unguarded, the sweeps grow the error past ten times its
        // start; guarded, the solve restarts from its best at half the
        // relaxation until it contracts, never holds an iterate worse than
        // GROWN times its best, and ends no worse than it started.
        let started = || {
            let mut s = prepared();
            run_until(&mut s, "density source");
            s.dfsph.omega *= 4.0;
            s
        };
        let mut s = started();
        let start = solve_error(&s);
        let mut worst = start;
        for k in 0..200 {
            sweep(&mut s, chebyshev_weight(k));
            apply(&mut s);
            worst = worst.max(solve_error(&s));
        }
        assert!(
            worst > GROWN * start,
            "unguarded: worst {worst:e}, start {start:e}"
        );

        let mut s = started();
        let omega = s.dfsph.omega;
        let mut seen = start;
        for _ in 0..200 {
            jacobi_update(&mut s).unwrap_or_else(|e| panic!("{e}"));
            apply_stage(&mut s).unwrap_or_else(|e| panic!("{e}"));
            let error = s.current.residual;
            assert!(error <= GROWN * seen, "held {error:e}, best {seen:e}");
            seen = seen.min(error);
        }
        assert!(
            s.dfsph.omega <= omega / 4.0,
            "omega {} from {omega}",
            s.dfsph.omega
        );
        finish(&mut s, 1.0);
        let report = s.dfsph.reports[1];
        assert!(
            report.error <= start,
            "ended at {:e}, started at {start:e}",
            report.error
        );
        assert_eq!(report.error, seen);
        assert_eq!(
            solve_error(&s),
            seen,
            "the best iterate's residual is the one held"
        );
    }

    #[test]
    fn the_accelerated_sweeps_reach_the_plain_sweeps_pressures_in_fewer() {
        // The density solve of the tank's first step, cold, to an error of
        // 1e-9: Chebyshev's sweeps and plain projected Jacobi's find the
        // same stiffnesses (the complementarity problem's one solution),
        // the accelerated ones in fewer sweeps (measured: 1,653 against
        // 5,311, the stiffnesses within 2.5e-6 of the largest).
        let solve = |accelerated: bool| {
            let mut s = prepared();
            run_until(&mut s, "density source");
            s.dfsph.kappa.fill(0.0);
            s.dfsph.r.clone_from(&s.dfsph.source);
            s.dfsph.reports[1].iterations = 0;
            let mut sweeps = 0;
            while solve_error(&s) > 1e-9 && sweeps < 20_000 {
                if accelerated {
                    jacobi_update(&mut s).unwrap_or_else(|e| panic!("{e}"));
                } else {
                    sweep(&mut s, 1.0);
                }
                apply_stage(&mut s).unwrap_or_else(|e| panic!("{e}"));
                sweeps += 1;
            }
            (s.dfsph.kappa.clone(), sweeps, solve_error(&s))
        };
        let (fast, n_fast, e_fast) = solve(true);
        let (plain, n_plain, e_plain) = solve(false);
        assert!(e_fast <= 1e-9 && e_plain <= 1e-9, "{e_fast:e} {e_plain:e}");
        let largest = plain.iter().fold(0.0f64, |m, k| m.max(k.abs()));
        let worst = fast
            .iter()
            .zip(&plain)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            largest > 0.0 && worst <= 1e-4 * largest,
            "{worst:e} of {largest:e}"
        );
        assert!(n_fast < n_plain, "{n_fast} sweeps against {n_plain}");
        eprintln!(
            "chebyshev {n_fast} sweeps, plain {n_plain}; stiffnesses within {:.1e}",
            worst / largest
        );
    }

    #[test]
    fn the_density_solve_predicts_rest_density() {
        let mut s = prepared();
        run_until(&mut s, "density finish");
        let tol = settings(&s.model).max_density_error;
        let dt = s.current.dt;
        let rate = divergence_by_brute_force(&s, &s.v_new);
        let compression = (0..s.x.len())
            .map(|i| (s.rho_new[i] + dt * rate[i] - 1000.0).max(0.0))
            .sum::<f64>()
            / (1000.0 * s.x.len() as f64);
        assert!(
            compression <= tol,
            "predicted compression {compression:.2e}, tolerance {tol:e}"
        );
        assert!(s.dfsph.reports[1].converged);
    }

    #[test]
    fn the_factor_is_the_diagonal_and_m_a_is_symmetric() {
        let mut s = prepared();
        let dt2 = s.current.dt * s.current.dt;
        let n = s.x.len();
        // A corner particle and its neighbours (walls on two sides), an
        // interior particle and its neighbours.
        let mut picks: Vec<usize> = Vec::new();
        for centre in [0, n / 2 + 10] {
            picks.extend(s.neighbours.of(centre).iter().map(|&j| j as usize));
        }
        picks.sort_unstable();
        picks.dedup();
        let cols: Vec<Vec<f64>> = picks.iter().map(|&j| column(&mut s, j)).collect();
        for (c, &j) in picks.iter().enumerate() {
            let d = dt2 * s.dfsph.diag[j];
            assert!(
                (cols[c][j] - d).abs() <= 1e-9 * d,
                "A_jj {} against the factor {d}",
                cols[c][j]
            );
            for (e, &k) in picks.iter().enumerate() {
                let (a, b) = (s.m[k] * cols[c][k], s.m[j] * cols[e][j]);
                assert!(
                    (a - b).abs() <= 1e-9 * d,
                    "M A not symmetric at ({k}, {j}): {a} against {b}"
                );
            }
        }
    }

    #[test]
    fn the_fused_pass_sums_the_density_as_the_density_stage_does() {
        // The tank's walls take part in both sums; the pass over the pairs
        // that also fills the factors must leave the same densities, bit
        // for bit, as the density stage's own sum.
        let mut s = prepared();
        let fused = s.rho_new.clone();
        s.density_stage();
        assert!(s.wall.iter().any(Option::is_some), "the walls take part");
        assert_eq!(fused, s.rho_new);
    }
}
