//! How the resolved model chooses dt.

/// How dt is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStepping<T> {
    /// A fixed dt (s).
    Fixed {
        /// dt > 0.
        dt: f64,
    },
    /// The CFL step ([`cfl_time_step`](crate::cfl_time_step)) bounded by
    /// [`bounded_cfl_step`](crate::bounded_cfl_step).
    Cfl {
        /// Advection/sound factor l_v.
        lambda_v: T,
        /// Force factor l_f.
        lambda_f: T,
        /// Viscous factor l_nu.
        lambda_nu: T,
        /// Density-diffusion factor l_delta
        /// ([`diffusion_time_step`](crate::diffusion_time_step)).
        lambda_delta: T,
        /// Lower bound: a step below it stops the run as unstable.
        dt_min: f64,
        /// Upper bound.
        dt_max: f64,
    },
}
