//! Contract (validation): plane Poiseuille flow between no-slip walls
//! (the built-in `poiseuille-2d`), the
//! set-up of Morris, Fox & Zhu (1997): a channel L = 1 mm wide, periodic
//! along the flow, water at rest (nu = 1e-6 m^2/s) driven from t = 0 by a
//! body force F = 1e-4 m/s^2 along the walls, so that the steady profile
//! `F / (2 nu) y (L - y)` peaks at 1.25e-5 m/s (Re = 0.0125). The exact
//! start-up is the series
//!
//! `v(y, t) = F / (2 nu) y (L - y) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3)
//! sin((2n+1) pi y / L) exp(-(2n+1)^2 pi^2 nu t / L^2)`.
//!
//! With Morris et al.'s viscosity and the density map's no-slip share
//! (`sph_boundaries::MorrisNoSlip`, layered walls), 30 particles across
//! (h = 3 dx, the cell volume: the kernel-sum volume's masses are the
//! lattice sum, 1 %, light, and so is the viscous sum), the L-infinity
//! error of the particles' velocity against the series, relative to the
//! steady peak, at t = 0.02, 0.1, 0.2 and 1 s (the last within 5e-5 of
//! steady): at most 1 % (issue 17's target), WCSPH and DFSPH, on every
//! backend (serial f64, rayon f32, the GPU's f32).
//!
//! Measured, WCSPH and DFSPH on every backend alike: 0.16 / 0.19 / 0.32 /
//! 0.50 %; the
//! cross-stream speed at most 5.4e-7 of the peak. With Morris et al.'s
//! own eta (0.0025 h^2) and beta_max (1.5): 0.99 / 2.15 / 2.79 / 4.36 %.

use crate::conformance::backends;
use sph::core::scene::Scene;

const L: f64 = 1e-3;
const NU: f64 = 1e-6;
const F: f64 = 1e-4;
const PEAK: f64 = F * L * L / (8.0 * NU);

/// The state equation of the built-in `poiseuille-2d`, which DFSPH's
/// variant replaces.
const EOS: &str = r#"eos = { type = "tait", sound_speed = 1.25e-4, gamma = 7.0 }"#;

/// The built-in `poiseuille-2d` with `pressure` in place of its state
/// equation.
fn channel(pressure: &str) -> Scene {
    let text = sph::scenes::builtin("poiseuille-2d").unwrap();
    assert!(text.contains(EOS), "poiseuille-2d's state equation changed");
    Scene::from_toml_str(&text.replace(EOS, pressure)).unwrap_or_else(|e| panic!("{e}"))
}

/// The series solution at height `y` and time `t`.
fn exact(y: f64, t: f64) -> f64 {
    let steady = F / (2.0 * NU) * y * (L - y);
    let pi = std::f64::consts::PI;
    let transient: f64 = (0..200)
        .map(|n| {
            let m = f64::from(2 * n + 1);
            4.0 * F * L * L / (NU * pi.powi(3) * m.powi(3))
                * (m * pi * y / L).sin()
                * (-(m * m) * pi * pi * NU * t / (L * L)).exp()
        })
        .sum();
    steady - transient
}

/// `max_i |v_x,i - v(y_i, t)| / PEAK` at each time of `times`, and the
/// largest `|v_y|` over PEAK.
fn errors(subject: &backends::Subject, scene: &Scene, times: &[f64]) -> (Vec<f64>, f64) {
    let mut solver = subject
        .builder
        .build::<2>(scene)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut cross: f64 = 0.0;
    let errors = times
        .iter()
        .map(|&t| {
            solver.advance_to(t).unwrap();
            let s = solver.snapshot().unwrap();
            let t = solver.time();
            cross = cross.max(s.velocities.iter().map(|v| v.y.abs()).fold(0.0, f64::max));
            s.positions
                .iter()
                .zip(&s.velocities)
                .map(|(x, v)| (v.x - exact(x.y, t)).abs())
                .fold(0.0, f64::max)
                / PEAK
        })
        .collect();
    (errors, cross / PEAK)
}

#[test]
fn poiseuille_start_up_and_steady_profile_within_one_percent() {
    let times = [0.02, 0.1, 0.2, 1.0];
    for subject in backends::all() {
        for (name, pressure) in [
            (
                "wcsph",
                r#"eos = { type = "tait", sound_speed = 1.25e-4, gamma = 7.0 }"#,
            ),
            ("dfsph", r#"pressure = { type = "dfsph" }"#),
        ] {
            let label = format!("{} {name}", subject.label);
            let (e, cross) = errors(&subject, &channel(pressure), &times);
            eprintln!(
                "poiseuille {label}: L-inf / peak at t = {times:?}: {e:.4?}, |v_y| {cross:.2e}"
            );
            for (t, e) in times.iter().zip(&e) {
                assert!(
                    *e <= 0.01,
                    "{label}: L-inf error {e} of the peak at t = {t}"
                );
            }
        }
    }
}
