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

/// The continuity density's diffusion limit on the step, `l_delta /
/// k_max`, or `None` where `k_max` is zero (no diffusion).
///
/// The diffusion term of Molteni & Colagrossi (2009) is, per particle,
/// `d rho_i / dt = D sum_j V_j |gf_ij| r^2 / (r^2 + eta^2) (rho_j - rho_i)`
/// (`D = 2 delta h_s c0`, `V_j = m_j / rho_j`, `grad W_ij = r gf_ij`, the
/// hydrostatic part aside), so its Jacobian has the diagonal `-k_i`,
/// `k_i = D sum_j V_j |gf_ij| r^2 / (r^2 + eta^2)`, and off-diagonal row
/// sums of `k_i`. By Gershgorin's theorem every eigenvalue lies within
/// the disc of centre `-k_max` and radius `k_max`, and the forward Euler
/// update is stable for `dt <= 1 / k_max`: each new density is then a
/// convex combination of the old ones. The backends sum `k_i = D sum_j
/// V_j |gf_ij|` (without the factor `r^2 / (r^2 + eta^2) <= 1`, an upper
/// bound), and `l_delta` = 1 is the bound. In a full neighbourhood at rest
/// density `k dt` is about 0.3 at the sound speed's `l_v` = 0.4, so the
/// limit does not bind there; it binds where particles pack closer than
/// their masses' volumes `m / rho` (a dam break's jet driven into the
/// tank's corner, where the diffusion without it diverged:
/// docs/validation.md).
///
/// # Example
/// ```
/// let dt = sph_core::diffusion_time_step(0.5_f64, 2.0e4).unwrap();
/// assert!((dt - 2.5e-5).abs() < 1e-18);
/// assert!(sph_core::diffusion_time_step(0.5_f64, 0.0).is_none());
/// ```
#[must_use]
pub fn diffusion_time_step<T: Real>(lambda_delta: T, k_max: T) -> Option<T> {
    (k_max > T::zero()).then(|| lambda_delta / k_max)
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
