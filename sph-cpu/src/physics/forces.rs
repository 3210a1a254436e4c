//! The force terms, each a pure function of one particle or one pair. The
//! schemes assemble them (`scheme::wcsph::forces`).

use nalgebra::SVector;
use sph_core::Real;
use sph_core::kernels::KernelLaplacian;
use sph_core::model::{MORRIS_ETA2, Viscosity};
use sph_core::scene::PressureForm;

/// Read-only particle state the force terms need.
#[derive(Clone, Copy, Debug)]
pub struct State<'a, T, const D: usize> {
    /// Positions.
    pub x: &'a [SVector<T, D>],
    /// Velocities.
    pub v: &'a [SVector<T, D>],
    /// Masses.
    pub m: &'a [T],
    /// Densities.
    pub rho: &'a [T],
    /// Pressures.
    pub p: &'a [T],
    /// `p / rho^2` per particle (symmetric form), precomputed once a step.
    pub p_over_rho2: &'a [T],
    /// `m / rho` (volume) per particle, precomputed once a step.
    pub volume: &'a [T],
}

/// The [`State`] of a `CpuSolver` (`$s`) for its force pass: positions,
/// velocities, masses, the step's densities and pressures, and the
/// per-particle `p / rho^2` and volumes, each a borrow of its own field (so
/// that the pass may write another field, its accelerations, beside it).
macro_rules! force_state {
    ($s:expr) => {
        $crate::physics::State {
            x: &$s.x,
            v: &$s.v,
            m: &$s.m,
            rho: &$s.rho_new,
            p: &$s.p_new,
            p_over_rho2: &$s.p_over_rho2,
            volume: &$s.volume,
        }
    };
}
pub(crate) use force_state;

/// Particle `i`'s own values in its pair loop, read once per particle.
#[derive(Clone, Copy, Debug)]
pub struct Own<T, const D: usize> {
    /// Its index.
    pub i: usize,
    /// Velocity.
    pub v: SVector<T, D>,
    /// Density.
    pub rho: T,
    /// Pressure.
    pub p: T,
    /// `p / rho^2`.
    pub p_over_rho2: T,
}

impl<T: Real, const D: usize> Own<T, D> {
    /// Particle `i` of `s`.
    #[inline(always)]
    #[must_use]
    pub fn of(s: &State<'_, T, D>, i: usize) -> Self {
        Self {
            i,
            v: s.v[i],
            rho: s.rho[i],
            p: s.p[i],
            p_over_rho2: s.p_over_rho2[i],
        }
    }
}

/// Pair `(i, j)`'s share of the pressure sum, without the form's constant
/// factor ([`pressure_acceleration`]): seed form (Mueller et al. 2003)
/// `(p_i + p_j) m_j / rho_j grad W_ij`, symmetric form (Monaghan 1992)
/// `m_j (p_i / rho_i^2 + p_j / rho_j^2) grad W_ij`, with `grad W_ij = r gf`.
/// Both are antisymmetric in (i, j) once multiplied by m_i: both conserve
/// momentum.
#[inline(always)]
pub fn pressure_pair<T: Real, const D: usize, const SYMMETRIC: bool>(
    own: &Own<T, D>,
    s: &State<'_, T, D>,
    j: usize,
    r: &SVector<T, D>,
    gf: T,
) -> SVector<T, D> {
    if SYMMETRIC {
        r * (s.m[j] * (own.p_over_rho2 + s.p_over_rho2[j]) * gf)
    } else {
        r * ((own.p + s.p[j]) * s.volume[j] * gf)
    }
}

/// The pressure acceleration of particle `i` from its pair sum: `-sum / (2
/// rho_i)` (seed form) or `-sum` (symmetric).
#[inline(always)]
pub fn pressure_acceleration<T: Real, const D: usize>(
    form: PressureForm,
    sum: SVector<T, D>,
    rho_i: T,
) -> SVector<T, D> {
    match form {
        PressureForm::Seed => sum * (-T::of(0.5) / rho_i),
        PressureForm::Symmetric => -sum,
    }
}

/// Pair `(i, j)`'s share of the viscosity sum, without Mueller's `mu /
/// rho_i` or Morris's `nu`: Mueller et al. (2003) `(v_j - v_i) m_j / rho_j
/// lap W_ij`; Morris, Fox & Zhu (1997) `m_j (rho_i + rho_j) / (rho_i
/// rho_j) r^2 gf / (r^2 + eta^2) (v_i - v_j)` (`r . grad W_ij = r^2 gf`,
/// `eta^2 = MORRIS_ETA2 h^2`, a difference Laplacian that is exact for
/// quadratic fields on a symmetric neighbourhood); or
/// Monaghan's (1992) `-m_j Pi_ij grad W_ij` with `Pi_ij = (-alpha c mu +
/// beta mu^2) / rho_bar`, `mu = h min(v_ij . r_ij, 0) / (r^2 + eps2)`,
/// `eps2 = 0.01 h^2` (passed in, formed once per particle).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // a pair: both particles and their geometry
pub fn viscosity_pair<T: Real, const D: usize>(
    visc: &Viscosity<T, D>,
    own: &Own<T, D>,
    s: &State<'_, T, D>,
    j: usize,
    r: &SVector<T, D>,
    (d2, d, gf): (T, T, T),
    (h, eps2, sound_speed): (T, T, T),
) -> SVector<T, D> {
    match visc {
        Viscosity::Mueller { kernel, .. } => {
            (s.v[j] - own.v) * (s.volume[j] * kernel.laplacian_w(d))
        }
        Viscosity::Morris { .. } => {
            let rho_j = s.rho[j];
            let eta2 = h * h * T::of(MORRIS_ETA2);
            let w = s.m[j] * (own.rho + rho_j) / (own.rho * rho_j) * d2 * gf / (d2 + eta2);
            (own.v - s.v[j]) * w
        }
        Viscosity::Monaghan { alpha, beta } => {
            // Written with one division and no branch (approaching and
            // receding pairs alternate unpredictably).
            let vr = (own.v - s.v[j]).dot(r).min(T::zero());
            let rho_bar = (own.rho + s.rho[j]) * T::of(0.5);
            let inv = T::one() / ((d2 + eps2) * rho_bar);
            let mu = h * vr * rho_bar * inv;
            let pi_ij = h * vr * inv * (*beta * mu - *alpha * sound_speed);
            -(r * (s.m[j] * pi_ij * gf))
        }
    }
}

/// The viscous acceleration of particle `i` from its pair sum.
#[inline(always)]
pub fn viscosity_acceleration<T: Real, const D: usize>(
    visc: &Viscosity<T, D>,
    sum: SVector<T, D>,
    rho_i: T,
) -> SVector<T, D> {
    match visc {
        Viscosity::Mueller { mu, .. } => sum * (*mu / rho_i),
        Viscosity::Morris { nu } => sum * *nu,
        Viscosity::Monaghan { .. } => sum,
    }
}
