//! The equation of state a scene chooses.

use super::{Linear, Tait};
use crate::{ParameterError, Real};
use serde::{Deserialize, Serialize};

/// An equation of state as written in a scene file (`[physics.eos]`):
///
/// ```toml
/// type = "tait"          # or "linear"
/// sound_speed = 20.0     # tait: c0
/// gamma = 7.0            # tait
/// clamp_negative = true  # optional, default false
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum EosSpec {
    /// `p = k (rho - rho0)`; see [`Linear`].
    Linear {
        /// k.
        stiffness: f64,
        /// Replace negative pressure by 0.
        #[serde(default)]
        clamp_negative: bool,
    },
    /// `p = B ((rho/rho0)^gamma - 1)`; see [`Tait`].
    Tait {
        /// c0.
        sound_speed: f64,
        /// gamma.
        gamma: f64,
        /// Replace negative pressure by 0.
        #[serde(default)]
        clamp_negative: bool,
    },
}

/// A built equation of state.
///
/// # Example
/// ```
/// use sph_core::eos::{Eos, EosSpec};
/// let eos = Eos::<f64>::new(&EosSpec::Linear { stiffness: 10.0, clamp_negative: false }, 10.0).unwrap();
/// assert_eq!(eos.pressure(10.0), 0.0);
/// assert_eq!(eos.pressure(11.0), 10.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eos<T> {
    /// See [`Linear`].
    Linear(Linear<T>),
    /// See [`Tait`].
    Tait(Tait<T>),
}

impl<T: Real> Eos<T> {
    /// The lowest density the law gives a pressure for: the rest density
    /// where it clamps negative pressures to zero (every density below
    /// stands for the same state, a liquid at rest density that has no
    /// tension), none otherwise. The continuity equation keeps its
    /// densities at or above it.
    #[must_use]
    pub fn density_floor(&self) -> Option<T> {
        match self {
            Eos::Linear(l) => l.clamp_negative.then_some(l.rest_density),
            Eos::Tait(t) => t.clamp_negative.then_some(t.rest_density),
        }
    }

    /// Builds the law of `spec` for rest density `rest_density`.
    pub fn new(spec: &EosSpec, rest_density: f64) -> Result<Self, ParameterError> {
        let rho0 = T::of(rest_density);
        Ok(match *spec {
            EosSpec::Linear {
                stiffness,
                clamp_negative,
            } => Eos::Linear(Linear::new(T::of(stiffness), rho0, clamp_negative)?),
            EosSpec::Tait {
                sound_speed,
                gamma,
                clamp_negative,
            } => Eos::Tait(Tait::new(
                T::of(sound_speed),
                T::of(gamma),
                rho0,
                clamp_negative,
            )?),
        })
    }

    /// Pressure at density `rho`.
    #[inline]
    pub fn pressure(&self, rho: T) -> T {
        match self {
            Eos::Linear(l) => l.pressure(rho),
            Eos::Tait(t) => t.pressure(rho),
        }
    }

    /// The density at which the unclamped law gives pressure `p`: its
    /// inverse (`rho0 + p / k`; `rho0 (1 + p / B)^(1 / gamma)`), for
    /// initial states with a pressure field. `None` where no density gives
    /// `p` (Tait below `-B`).
    #[must_use]
    pub fn density(&self, p: T) -> Option<T> {
        let rho = match self {
            Eos::Linear(l) => l.rest_density + p / l.stiffness,
            Eos::Tait(t) => {
                let base = T::one() + p / t.b();
                if base <= T::zero() {
                    return None;
                }
                t.rest_density * base.powf(T::one() / t.gamma)
            }
        };
        (rho.finite() && rho > T::zero()).then_some(rho)
    }

    /// `d rho / d p = 1 / c^2` at density `rho` (the unclamped law): how
    /// much denser the fluid is per pascal.
    #[inline]
    pub fn drho_dp(&self, rho: T) -> T {
        match self {
            Eos::Linear(l) => T::one() / l.stiffness,
            Eos::Tait(t) => t.drho_dp(rho),
        }
    }

    /// `q = rho d rho / d p` at `max(rho, rho0)`: the factor of the
    /// hydrostatic density difference `q g . x_ji` that the density
    /// diffusion leaves alone (`DensitySpec::Continuity`). Below rest
    /// density the fluid is in tension, where a clamped law has no
    /// pressure and no hydrostatic profile holds; there q keeps its rest
    /// value, `rho0 / c0^2`. At the density itself, Tait's `q ~ rho^(2 -
    /// gamma)` grows without bound as a splash thins out, and the diffusion
    /// it scales drove an isolated pair's density from 170 to -142 kg/m^3
    /// in 30 steps (the Lobovsky dam break at H/80).
    #[inline]
    pub fn hydrostatic_q(&self, rho: T) -> T {
        let r = rho.max(self.rest_density());
        r * self.drho_dp(r)
    }

    /// Speed of sound at rest density, for the CFL condition.
    pub fn sound_speed(&self) -> T {
        match self {
            Eos::Linear(l) => l.sound_speed(),
            Eos::Tait(t) => t.sound_speed,
        }
    }

    /// Rest density rho0.
    pub fn rest_density(&self) -> T {
        match self {
            Eos::Linear(l) => l.rest_density,
            Eos::Tait(t) => t.rest_density,
        }
    }
}

/// `Ok` if `v` is finite and > 0, else an error naming `name`.
pub(crate) fn positive<T: Real>(name: &str, v: T) -> Result<(), ParameterError> {
    let f = v.as_f64();
    if f.is_finite() && f > 0.0 {
        Ok(())
    } else {
        Err(ParameterError::new(name, "must be finite and > 0", f))
    }
}
