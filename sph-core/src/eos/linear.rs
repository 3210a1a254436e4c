//! The linear equation of state of the seed program.

use crate::{ParameterError, Real};

/// `p = k (rho - rho0)`, the ideal-gas-like law of Desbrun & Gascuel (1996)
/// and of the seed program, with optional clamping of negative pressure to
/// zero (which suppresses the tensile instability at free surfaces).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linear<T> {
    /// Stiffness k (pressure per unit density), > 0.
    pub stiffness: T,
    /// Rest density rho0, > 0.
    pub rest_density: T,
    /// Whether negative pressures are replaced by 0.
    pub clamp_negative: bool,
}

impl<T: Real> Linear<T> {
    /// Checks the parameters.
    pub fn new(
        stiffness: T,
        rest_density: T,
        clamp_negative: bool,
    ) -> Result<Self, ParameterError> {
        crate::eos::equation_of_state::positive("stiffness", stiffness)?;
        crate::eos::equation_of_state::positive("rest_density", rest_density)?;
        Ok(Self {
            stiffness,
            rest_density,
            clamp_negative,
        })
    }

    /// Pressure at density `rho`.
    #[inline]
    pub fn pressure(&self, rho: T) -> T {
        let p = self.stiffness * (rho - self.rest_density);
        if self.clamp_negative {
            p.max(T::zero())
        } else {
            p
        }
    }

    /// Speed of sound `sqrt(dp/drho) = sqrt(k)`.
    pub fn sound_speed(&self) -> T {
        self.stiffness.sqrt()
    }
}
