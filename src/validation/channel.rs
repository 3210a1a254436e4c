//! Plane Poiseuille and Couette flow between no-slip walls a width `L`
//! apart, set going from rest at t = 0: the series solutions that the
//! built-in `poiseuille-2d` and `couette-2d` (Morris, Fox & Zhu 1997's
//! set-ups) are measured against.

use std::f64::consts::PI;

/// Poiseuille flow driven by a body force `force` along the walls, in a
/// fluid of kinematic viscosity `nu`: the velocity at height `y` above the
/// lower wall at time `t`, `F / (2 nu) y (L - y) - sum_n 4 F L^2 / (nu
/// pi^3 (2n+1)^3) sin((2n+1) pi y / L) exp(-(2n+1)^2 pi^2 nu t / L^2)`
/// (200 terms).
///
/// # Example
/// ```
/// use sph::validation::channel::poiseuille;
/// // At rest at t = 0; the steady peak F L^2 / (8 nu) in the middle.
/// assert!(poiseuille(1e-4, 1e-6, 1e-3, 5e-4, 0.0).abs() < 1e-9);
/// assert!((poiseuille(1e-4, 1e-6, 1e-3, 5e-4, 100.0) - 1.25e-5).abs() < 1e-12);
/// ```
#[must_use]
pub fn poiseuille(force: f64, nu: f64, width: f64, y: f64, t: f64) -> f64 {
    let l = width;
    let transient: f64 = (0..200)
        .map(|n| {
            let m = f64::from(2 * n + 1);
            4.0 * force * l * l / (nu * PI.powi(3) * m.powi(3))
                * (m * PI * y / l).sin()
                * (-(m * m) * PI * PI * nu * t / (l * l)).exp()
        })
        .sum();
    force / (2.0 * nu) * y * (l - y) - transient
}

/// Couette flow driven by the upper wall moving along itself at `speed`:
/// the velocity at height `y` at time `t`, `U y / L + sum_n 2 U (-1)^n /
/// (n pi) sin(n pi y / L) exp(-n^2 pi^2 nu t / L^2)` (2000 terms).
#[must_use]
pub fn couette(speed: f64, nu: f64, width: f64, y: f64, t: f64) -> f64 {
    let l = width;
    let transient: f64 = (1..2000)
        .map(|n| {
            let m = f64::from(n);
            let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
            2.0 * speed * sign / (m * PI)
                * (m * PI * y / l).sin()
                * (-(m * m) * PI * PI * nu * t / (l * l)).exp()
        })
        .sum();
    speed * y / l + transient
}
