//! Quantities every backend derives from a scene the same way.

use super::{
    BoundaryModel, DensitySpec, Physics, PressureForm, PressureSolver, Scene, TimeStep,
    ViscositySpec, WallFriction, WallLayers,
};
use crate::eos::EosSpec;

impl Physics {
    /// The form of the pressure force: the scene's, or by default the
    /// seed's for the state equation and the symmetric form for DFSPH (its
    /// only one).
    #[must_use]
    pub fn pressure_form(&self) -> PressureForm {
        self.pressure_form.unwrap_or(match self.pressure {
            PressureSolver::StateEquation => PressureForm::Seed,
            PressureSolver::Dfsph { .. } => PressureForm::Symmetric,
        })
    }
}

impl Scene {
    /// Speed of sound at rest density: `sqrt(k)` for the linear EOS, `c0`
    /// for Tait; 0 for an incompressible pressure solver (DFSPH), which has
    /// no acoustic limit on its step.
    #[must_use]
    pub fn sound_speed(&self) -> f64 {
        match self.physics.eos {
            Some(EosSpec::Linear { stiffness, .. }) => stiffness.sqrt(),
            Some(EosSpec::Tait { sound_speed, .. }) => sound_speed,
            None => 0.0,
        }
    }

    /// Kinematic viscosity for the CFL viscous limit `dt <= lambda_nu h^2 /
    /// nu`: `mu / rho0` (Mueller), `4 nu` (Morris: his own bound, `0.125
    /// h_s^2 / nu` with `h_s = h / 2`), Monaghan's equivalent `alpha h c /
    /// (2 (D + 2))`, or 0; or, if larger, the walls' friction's equivalent
    /// `4 nu_f h / y_min`. Friction drags a particle's slip at the rate
    /// `2 |dGamma/dphi| (nu_f / y) (y+ / u+)`: in the viscous sublayer
    /// (`y+ = u+`) at most `4 nu_f / (h y_min)` (`|dGamma/dphi| <= 2 / h`
    /// for every kernel), so the limit keeps that explicit drag's step at
    /// `lambda_nu` of its time scale; where the law's turbulent
    /// enhancement is large the slip is fast and the CFL's velocity limit
    /// holds the step to `lambda_v 4 / u+^2` of it.
    #[must_use]
    pub fn kinematic_viscosity(&self) -> f64 {
        let ph = &self.physics;
        let bulk = match ph.viscosity {
            ViscositySpec::Mueller { mu } => mu / ph.rest_density,
            // Morris et al. bound the step by 0.125 h_s^2 / nu with h_s = h / 2
            // their smoothing length: lambda_nu h^2 / (4 nu) here, so that
            // their operator (whose spectral radius is about 4 times
            // Mueller's at the same nu) steps stably at the default
            // lambda_nu.
            ViscositySpec::Morris { nu } => 4.0 * nu,
            ViscositySpec::Monaghan { alpha, .. } => {
                alpha * ph.smoothing_length * self.sound_speed()
                    / (2.0 * (self.dimension as f64 + 2.0))
            }
            ViscositySpec::None => 0.0,
        };
        let friction = self
            .wall_friction()
            .map_or(0.0, |(nu, y_min)| 4.0 * nu * ph.smoothing_length / y_min);
        bulk.max(friction)
    }

    /// Speed beyond which a run counts as unstable: `numerics.speed_limit`,
    /// or 100 times the speed of sound; without one (DFSPH), the speed at
    /// which a particle crosses the kernel support in the shortest step the
    /// scene allows (`h / dt_min`, or `h / dt` for a fixed step).
    #[must_use]
    pub fn speed_limit(&self) -> f64 {
        self.numerics.speed_limit.unwrap_or_else(|| {
            let c = self.sound_speed();
            if c > 0.0 {
                100.0 * c
            } else {
                let shortest = match self.time.step {
                    TimeStep::Fixed { dt } => dt,
                    TimeStep::Cfl { dt_min, .. } => dt_min,
                };
                self.physics.smoothing_length / shortest
            }
        })
    }

    /// The spacing of the density map's solid layers
    /// ([`WallLayers::FluidSpacing`]): the smallest spacing of the fluid
    /// blocks; `None` for the continuum map or another boundary model.
    #[must_use]
    pub fn wall_layer_spacing(&self) -> Option<f64> {
        match self.boundary.model {
            BoundaryModel::DensityMap {
                layers: WallLayers::FluidSpacing,
                ..
            } => self.min_spacing(),
            _ => None,
        }
    }

    /// The walls' friction as the backends apply it: the kinematic
    /// viscosity of Spalding's law and the least wall distance a particle
    /// is taken to be at, half the smallest fluid spacing (a particle stands
    /// for the fluid within half a spacing of it; without fluid, half of h).
    /// `None` without friction.
    #[must_use]
    pub fn wall_friction(&self) -> Option<(f64, f64)> {
        let WallFriction::Spalding {
            kinematic_viscosity,
        } = self.boundary.friction?;
        let spacing = self.min_spacing().unwrap_or(self.physics.smoothing_length);
        Some((kinematic_viscosity, 0.5 * spacing))
    }

    /// The smallest spacing of the fluid blocks; `None` without fluid.
    #[must_use]
    pub fn min_spacing(&self) -> Option<f64> {
        let s = self
            .fluid
            .iter()
            .map(|f| f.spacing)
            .fold(f64::INFINITY, f64::min);
        s.is_finite().then_some(s)
    }

    /// The neighbours a particle's support holds on the finest fluid
    /// lattice: the support's area (2D) or volume (3D) over the spacing's,
    /// `pi (h / dx)^2` or `4/3 pi (h / dx)^3`. `None` without fluid or
    /// with a spacing or support that is not positive; infinite where `h
    /// / dx` overflows. Validation bounds it by
    /// [`MAX_NEIGHBOURS`](super::MAX_NEIGHBOURS).
    #[must_use]
    pub fn lattice_neighbours(&self) -> Option<f64> {
        let dx = self.min_spacing().filter(|dx| *dx > 0.0)?;
        let h = self.physics.smoothing_length;
        if h.is_nan() || h <= 0.0 {
            return None;
        }
        let spans = h / dx;
        Some(if self.dimension == 3 {
            4.0 / 3.0 * std::f64::consts::PI * spans.powi(3)
        } else {
            std::f64::consts::PI * spans.powi(2)
        })
    }

    /// Whether the continuity density's diffusion keeps only the pairs
    /// that cannot raise the energy ([`DensitySpec::Continuity`]'s
    /// `dissipative`); false for summed density.
    #[must_use]
    pub fn dissipative_diffusion(&self) -> bool {
        matches!(
            self.physics.density,
            DensitySpec::Continuity {
                dissipative: true,
                ..
            }
        )
    }

    /// The continuity density's diffusion constants (Molteni & Colagrossi
    /// 2009), `(2 delta h_s c0, 0.01 h_s^2)` with `h_s = h / 2` the
    /// smoothing length of the support h: the diffusion's factor and the
    /// term keeping `1 / r^2` finite. `None` for summed density.
    #[must_use]
    pub fn density_diffusion(&self) -> Option<(f64, f64)> {
        match self.physics.density {
            DensitySpec::Summation => None,
            DensitySpec::Continuity { delta, .. } => {
                let hs = 0.5 * self.physics.smoothing_length;
                Some((2.0 * delta * hs * self.sound_speed(), 0.01 * hs * hs))
            }
        }
    }

    /// `rho0 |g| h`: the hydrostatic pressure one support below a free
    /// surface, below which the density-map walls scale their buoyancy term
    /// down (0 without gravity; the backends floor it at a tiny positive
    /// value before dividing by it).
    #[must_use]
    pub fn surface_pressure(&self) -> f64 {
        let ph = &self.physics;
        ph.rest_density * ph.gravity.iter().map(|g| g * g).sum::<f64>().sqrt() * ph.smoothing_length
    }
}
