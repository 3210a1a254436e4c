//! Initial flow fields of fluid blocks: a velocity and a pressure at every
//! particle instead of one velocity for the whole block.

use serde::{Deserialize, Serialize};

/// A flow a block starts with (`[[fluid]] flow = { type = ... }`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum InitialFlow {
    /// The Taylor-Green vortex array (Taylor & Green 1937), 2D: with
    /// `k = 2 pi / period`,
    /// `u = -U cos(k x) sin(k y)`, `v = U sin(k x) cos(k y)`,
    /// `p = -rho0 U^2 / 4 (cos(2 k x) + cos(2 k y))`, the exact solution of
    /// the incompressible Navier-Stokes equations at `t = 0`; at time `t`
    /// the velocity is multiplied by `exp(-2 k^2 nu t)` and the pressure by
    /// its square ([`TaylorGreen`]). The block starts with this velocity
    /// and, through the equation of state, the density that gives this
    /// pressure (masses `density * volume`; the continuity equation starts
    /// from it), so that no acoustic transient starts with the flow.
    TaylorGreen {
        /// The peak speed U at t = 0, m/s, > 0.
        speed: f64,
        /// The period along both axes, m, > 0 (the periodic domain's side).
        period: f64,
    },
}

impl InitialFlow {
    /// This flow's velocity and pressure (relative to the rest pressure) at
    /// `x`, with rest density `rest_density` (a 2D flow in a 3D scene, which
    /// validation refuses, would be zero along z).
    #[must_use]
    pub fn at<const D: usize>(&self, x: [f64; D], rest_density: f64) -> ([f64; D], f64) {
        match *self {
            InitialFlow::TaylorGreen { speed, period } => {
                let tg = TaylorGreen {
                    speed,
                    period,
                    rest_density,
                    nu: 0.0,
                };
                let (v, p) = tg.at(x[0], x.get(1).copied().unwrap_or(0.0), 0.0);
                (std::array::from_fn(|k| v.get(k).copied().unwrap_or(0.0)), p)
            }
        }
    }
}

/// The decaying Taylor-Green vortex: the exact solution that
/// [`InitialFlow::TaylorGreen`] starts, at any time.
///
/// # Example
/// ```
/// use sph_core::scene::TaylorGreen;
/// let tg = TaylorGreen { speed: 1.0, period: 1.0, rest_density: 1.0, nu: 0.01 };
/// let ([u, v], p) = tg.at(0.0, 0.25, 0.0);
/// assert!((u + 1.0).abs() < 1e-12 && v.abs() < 1e-12);
/// assert!((p - 0.0).abs() < 1e-12);
/// // The decay rate of the speed is 2 k^2 nu = 8 pi^2 / Re.
/// assert!((tg.decay(1.0) - (-8.0 * std::f64::consts::PI.powi(2) * 0.01).exp()).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaylorGreen {
    /// The peak speed U at t = 0.
    pub speed: f64,
    /// The period L along both axes.
    pub period: f64,
    /// The fluid's density rho0.
    pub rest_density: f64,
    /// The kinematic viscosity nu.
    pub nu: f64,
}

impl TaylorGreen {
    /// The factor `exp(-2 k^2 nu t)` by which the velocity has decayed at
    /// `t` (`exp(-8 pi^2 t / Re)` with `Re = U L / nu` for `U = L = 1`).
    #[must_use]
    pub fn decay(&self, t: f64) -> f64 {
        let k = 2.0 * std::f64::consts::PI / self.period;
        (-2.0 * k * k * self.nu * t).exp()
    }

    /// Velocity and pressure at `(x, y)` at time `t`.
    #[must_use]
    pub fn at(&self, x: f64, y: f64, t: f64) -> ([f64; 2], f64) {
        let k = 2.0 * std::f64::consts::PI / self.period;
        let f = self.speed * self.decay(t);
        let u = -f * (k * x).cos() * (k * y).sin();
        let v = f * (k * x).sin() * (k * y).cos();
        let p = -self.rest_density * f * f / 4.0 * ((2.0 * k * x).cos() + (2.0 * k * y).cos());
        ([u, v], p)
    }
}
