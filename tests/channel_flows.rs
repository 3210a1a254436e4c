//! Contract (validation): plane Poiseuille and Couette flow between
//! no-slip walls, the set-ups of Morris, Fox & Zhu (1997), as the built-in
//! `poiseuille-2d` and `couette-2d`. A channel L = 1 mm wide, periodic
//! along the flow, water at rest (nu = 1e-6 m^2/s), set going at t = 0:
//! - Poiseuille: by a body force F = 1e-4 m/s^2 along the walls, to the
//!   steady `F / (2 nu) y (L - y)`, peak U = 1.25e-5 m/s; the start-up is
//!   `v(y, t) = F / (2 nu) y (L - y) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3)
//!   sin((2n+1) pi y / L) exp(-(2n+1)^2 pi^2 nu t / L^2)`;
//! - Couette: by the top wall moving along itself at U = 1.25e-5 m/s
//!   (`boundary.moving`), to the steady `U y / L`; the start-up is
//!   `v(y, t) = U y / L + sum_n 2 U (-1)^n / (n pi) sin(n pi y / L)
//!   exp(-n^2 pi^2 nu t / L^2)`.
//!
//! With Morris et al.'s viscosity and the density map's no-slip share
//! (`sph_boundaries::MorrisNoSlip`, layered walls), 30 particles across
//! (h = 3 dx, the cell volume: the kernel-sum volume's masses are the
//! lattice sum, 1 %, light, and so is the viscous sum), the L-infinity
//! error of the particles' velocity against the series, relative to the
//! steady peak U, at t = 0.02, 0.1, 0.2 and 1 s (the last within 5e-5 of
//! steady): at most 1 % (issue 17's target), WCSPH and DFSPH, on every
//! backend (serial f64, rayon f32, the GPU's f32).
//!
//! Measured, WCSPH and DFSPH on every backend alike: Poiseuille 0.16 /
//! 0.19 / 0.32 / 0.50 %, the cross-stream speed at most 5.4e-7 U (with
//! Morris et al.'s own eta, 0.0025 h^2, and beta_max, 1.5: 0.99 / 2.15 /
//! 2.79 / 4.36 %); Couette 0.17 / 0.09 / 0.06 / 0.00 %, the cross-stream
//! speed at most 7.4e-7 U.

use crate::conformance::backends;
use sph::core::scene::Scene;

const L: f64 = 1e-3;
const NU: f64 = 1e-6;
/// Poiseuille's body force.
const F: f64 = 1e-4;
/// The steady peak of both flows.
const U: f64 = 1.25e-5;

/// The state equation of the built-in channels, which DFSPH's variants
/// replace.
const EOS: &str = r#"eos = { type = "tait", sound_speed = 1.25e-4, gamma = 7.0 }"#;

/// Built-in `name` with `pressure` in place of its state equation.
fn channel(name: &str, pressure: &str) -> Scene {
    let text = sph::scenes::builtin(name).unwrap();
    assert!(text.contains(EOS), "{name}'s state equation changed");
    Scene::from_toml_str(&text.replace(EOS, pressure)).unwrap_or_else(|e| panic!("{e}"))
}

/// Poiseuille's series at height `y` and time `t`.
fn poiseuille(y: f64, t: f64) -> f64 {
    sph::validation::channel::poiseuille(F, NU, L, y, t)
}

/// Couette's series at height `y` and time `t`.
fn couette(y: f64, t: f64) -> f64 {
    sph::validation::channel::couette(U, NU, L, y, t)
}

/// `max_i |v_x,i - exact(y_i, t)| / U` at each time of `times`, and the
/// largest `|v_y|` over U.
fn errors(
    subject: &backends::Subject,
    scene: &Scene,
    exact: fn(f64, f64) -> f64,
    times: &[f64],
) -> (Vec<f64>, f64) {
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
                / U
        })
        .collect();
    (errors, cross / U)
}

/// The contract on built-in `name` against `exact`.
fn within_one_percent(name: &str, exact: fn(f64, f64) -> f64) {
    let times = [0.02, 0.1, 0.2, 1.0];
    for subject in backends::all() {
        for (scheme, pressure) in [
            ("wcsph", EOS),
            ("dfsph", r#"pressure = { type = "dfsph" }"#),
        ] {
            let label = format!("{name}, {} {scheme}", subject.label);
            let (e, cross) = errors(&subject, &channel(name, pressure), exact, &times);
            eprintln!("{label}: L-inf / U at t = {times:?}: {e:.4?}, |v_y| {cross:.2e} U");
            for (t, e) in times.iter().zip(&e) {
                assert!(*e <= 0.01, "{label}: L-inf error {e} of U at t = {t}");
            }
        }
    }
}

#[test]
fn poiseuille_start_up_and_steady_profile_within_one_percent() {
    assert!((F * L * L / (8.0 * NU) - U).abs() < 1e-18);
    within_one_percent("poiseuille-2d", poiseuille);
}

#[test]
fn couette_start_up_and_steady_profile_within_one_percent() {
    within_one_percent("couette-2d", couette);
}

#[test]
fn validation_names_what_a_moving_wall_gets_wrong() {
    let base = sph::scenes::builtin("couette-2d").unwrap();
    let problems = |text: String| backends::problems(&text);
    let into = problems(base.replace("velocity = [1.25e-5, 0.0]", "velocity = [0.0, 1.0e-5]"));
    assert!(
        into.contains("boundary.moving[0].velocity") && into.contains("along itself"),
        "{into}"
    );
    let odd = problems(base.replace("normal = [0.0, -1.0]", "normal = [1.0, -1.0]"));
    assert!(odd.contains("boundary.moving[0].normal"), "{odd}");
    let mueller = problems(base.replace(
        r#"viscosity = { type = "morris", nu = 1e-6 }"#,
        r#"viscosity = { type = "mueller", mu = 1e-3 }"#,
    ));
    assert!(
        mueller.contains("boundary.moving") && mueller.contains("morris"),
        "{mueller}"
    );
}
