//! The CFL time step, shared by every backend.

use crate::Real;

/// `dt = min(l_v h / (c + v_max), l_f sqrt(h / a_max), l_nu h^2 / nu)`:
/// sound and advection, forces (Monaghan 1992), viscous diffusion. Terms with
/// a zero denominator impose no limit; the result is `None` when none does.
///
/// # Example
/// ```
/// // Sound limits here: 0.4 * 0.1 / (10 + 0).
/// let dt = sph_core::cfl_time_step((0.4, 0.25, 0.125), 0.1_f64, 10.0, 0.0, 0.0, 0.0).unwrap();
/// assert!((dt - 0.004).abs() < 1e-15);
/// ```
#[must_use]
pub fn cfl_time_step<T: Real>(
    lambdas: (T, T, T),
    h: T,
    sound_speed: T,
    v_max: T,
    a_max: T,
    nu: T,
) -> Option<T> {
    let (l_v, l_f, l_nu) = lambdas;
    let mut dt: Option<T> = None;
    let mut take = |v: T| dt = Some(dt.map_or(v, |d| d.min(v)));
    if sound_speed + v_max > T::zero() {
        take(l_v * h / (sound_speed + v_max));
    }
    if a_max > T::zero() {
        take(l_f * (h / a_max).sqrt());
    }
    if nu > T::zero() {
        take(l_nu * h * h / nu);
    }
    dt
}

/// The CFL step as a run takes it: `cfl` (or `dt_max` where nothing limits
/// the step) capped at `dt_max`; `Err(dt)` when that is below `dt_min`, which
/// every backend reports as `Unstable` (a step collapsing is a blow-up).
pub fn bounded_cfl_step(cfl: Option<f64>, dt_min: f64, dt_max: f64) -> Result<f64, f64> {
    let dt = cfl.unwrap_or(dt_max).min(dt_max);
    if dt < dt_min { Err(dt) } else { Ok(dt) }
}

/// The step `dt` as it lands on a time `max_dt` away (an output or end
/// time): `max_dt` itself where `dt` reaches it, and with CFL stepping
/// (`cfl`) half of it where `dt` would leave less than a whole step, so
/// that no step lands shorter than half its CFL step; `dt` otherwise. A
/// sliver of a step is no harm to a weakly compressible step, but DFSPH
/// corrects the whole density error within each step, with pressures and
/// velocity changes growing as the step shrinks: on hydrostatic-2d-dfsph,
/// sampled every 0.0125 s (2.5 steps of 5 ms), the slivers took the
/// averaged pressure's L2 error from 7 % to 50 %.
#[must_use]
pub fn landing_step(dt: f64, max_dt: Option<f64>, cfl: bool) -> f64 {
    match max_dt {
        Some(limit) if limit < dt => limit,
        Some(limit) if cfl && limit < 2.0 * dt => 0.5 * limit,
        _ => dt,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_landing_step_is_never_below_half_the_cfl_step() {
        assert_eq!(landing_step(1.0, None, true), 1.0);
        assert_eq!(landing_step(1.0, Some(3.0), true), 1.0);
        assert_eq!(landing_step(1.0, Some(1.5), true), 0.75);
        assert_eq!(landing_step(1.0, Some(0.75), true), 0.75);
        // Fixed steps are the scene's: only the landing one is cut.
        assert_eq!(landing_step(1.0, Some(1.5), false), 1.0);
        assert_eq!(landing_step(1.0, Some(0.5), false), 0.5);
        // From any start, landing takes no step below half of dt (but
        // where the time asked for is itself closer).
        for k in 1..200 {
            let (mut left, mut shortest) = (f64::from(k) * 0.037, f64::INFINITY);
            while left > 1e-12 {
                let step = landing_step(1.0, Some(left), true);
                shortest = shortest.min(step);
                left -= step;
            }
            assert!(
                shortest >= 0.5 || f64::from(k) * 0.037 < 1.0,
                "{k}: {shortest}"
            );
        }
    }

    #[test]
    fn smallest_limit_wins() {
        let dt: f64 = cfl_time_step((0.4, 0.25, 0.125), 0.1, 10.0, 0.0, 0.0, 0.0).unwrap();
        assert!((dt - 0.004).abs() < 1e-15);
        let dt: f64 = cfl_time_step((0.4, 0.25, 0.125), 0.1, 10.0, 0.0, 1e6, 0.0).unwrap();
        assert!((dt - 0.25 * (0.1f64 / 1e6).sqrt()).abs() < 1e-15);
        assert!(cfl_time_step::<f64>((0.4, 0.25, 0.125), 0.1, 0.0, 0.0, 0.0, 0.0).is_none());
    }

    #[test]
    fn bounded_step_caps_and_reports_collapse() {
        assert_eq!(bounded_cfl_step(Some(0.5), 1e-3, 0.1), Ok(0.1));
        assert_eq!(bounded_cfl_step(None, 1e-3, 0.1), Ok(0.1));
        assert_eq!(bounded_cfl_step(Some(1e-4), 1e-3, 0.1), Err(1e-4));
    }
}
