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

#[cfg(test)]
mod tests {
    use super::*;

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
