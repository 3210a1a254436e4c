//! Contract (validation): Morris, Fox & Zhu's (1997) laminar viscosity
//! converges to the Navier-Stokes term. A shear wave `v_x = U sin(k y)` is
//! an exact solution of the incompressible Navier-Stokes equations (no
//! pressure, no advection: `v . grad v = 0`) that decays as `exp(-nu k^2
//! t)`. The test starts a 60 x 60 block of water (no gravity, no wall
//! forces, transported density, so no pressure either) with that
//! velocity, two wavelengths tall, and fits `a sin(k y) + b cos(k y)` to
//! the x velocity of the particles more than 4 h from the block's edges,
//! where the kernel's support is full and the edges' one-sided sums have
//! not yet diffused in. Target: the fitted amplitude after 0.3 s within
//! 1 % of the exact decay (which takes it to 62 % of U), for WCSPH and
//! DFSPH on every backend (serial f64, rayon f32, the GPU's f32); the
//! transverse velocity below 5e-3 U.
//!
//! Measured (serial f64, rayon f32 and the GPU on lavapipe alike): WCSPH
//! 1.0032 and DFSPH 1.0032 of the exact amplitude (1.0058 with Morris et
//! al.'s own eta, `sph_core::model::MORRIS_ETA2`), transverse 9.1e-4 and
//! 5.5e-4 U. Mueller et al.'s (2003) viscosity on the same case is
//! reported beside it, not held to the target: 1.0020, 2.2e-3 U.

use crate::conformance::backends::{self, Subject};
use sph::core::scene::{Scene, ViscositySpec};

/// Spacing, particles per side, support radius (3 dx), kinematic viscosity.
pub const DX: f64 = 2.5e-3;
pub const N: usize = 60;
const NU: f64 = 1e-4;
/// The wave's amplitude and wavelength (two across the block).
const U: f64 = 1e-3;
const WAVELENGTH: f64 = N as f64 * DX / 2.0;
const DURATION: f64 = 0.3;

fn scene(pressure: &str) -> Scene {
    scene_in(pressure, "")
}

/// The block filling `[0, N dx]^2`, both axes periodic: no edge at all.
pub fn periodic_scene(pressure: &str) -> Scene {
    let side = N as f64 * DX;
    scene_in(
        pressure,
        &format!(
            "[domain]\nlower = [0.0, 0.0]\nupper = [{side}, {side}]\nperiodic = [true, true]\n"
        ),
    )
}

fn scene_in(pressure: &str, domain: &str) -> Scene {
    let side = N as f64 * DX;
    let toml = format!(
        r#"
name = "shear-wave-2d"
dimension = 2
[[fluid]]
origin = [{o}, {o}]
counts = [{N}, {N}]
spacing = {DX}
volume = "kernel-sum"
[physics]
smoothing_length = {h}
rest_density = 1000.0
gravity = [0.0, 0.0]
kernels = {{ density = "wendland-c2", pressure = "wendland-c2", viscosity = "wendland-c2" }}
pressure_form = "symmetric"
viscosity = {{ type = "morris", nu = {NU} }}
density = {{ type = "continuity", delta = 0.0 }}
{pressure}
[boundary]
# No wall forces: the geometry only bounds the statistics.
geometry = {{ type = "inside-box", center = [{c}, {c}], half_extents = [1.0, 1.0] }}
model = {{ type = "none" }}
[time]
duration = {DURATION}
step = {{ type = "cfl", dt_min = 1e-7, dt_max = 2.5e-3 }}
{domain}
"#,
        o = DX / 2.0,
        h = 3.0 * DX,
        c = side / 2.0,
    );
    Scene::from_toml_str(&toml).unwrap_or_else(|e| panic!("{e}"))
}

pub const WCSPH: &str = r#"eos = { type = "tait", sound_speed = 0.5, gamma = 7.0 }"#;
pub const DFSPH: &str = r#"pressure = { type = "dfsph" }"#;

/// The fitted amplitude over the exact one after `DURATION`, and the
/// largest transverse speed over U, on the particles more than 4 h from
/// the block's edges (open block) or on all of them (`periodic`), the
/// wave riding on a uniform stream `stream` along x.
pub fn decay(subject: &Subject, scene: &Scene, periodic: bool, stream: f64) -> (f64, f64) {
    let mut solver = subject
        .builder
        .build::<2>(scene)
        .unwrap_or_else(|e| panic!("{e}"));
    let k = 2.0 * std::f64::consts::PI / WAVELENGTH;
    let mut state = solver.save_state().unwrap();
    for (x, v) in state.positions.iter().zip(state.velocities.iter_mut()) {
        // Rounded to f32, which every precision's state holds exactly.
        v.x = f64::from((stream + U * (k * x.y).sin()) as f32);
    }
    solver.restore_state(&state).unwrap();
    solver.advance_to(DURATION).unwrap();
    let t = solver.time();
    let s = solver.snapshot().unwrap();
    let (lo, hi) = if periodic {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (4.0 * 3.0 * DX, N as f64 * DX - 4.0 * 3.0 * DX)
    };
    // Least squares for (a, b) in v_x = a sin(k y) + b cos(k y).
    let (mut ss, mut sc, mut cc, mut vs, mut vc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut transverse: f64 = 0.0;
    for (x, v) in s.positions.iter().zip(&s.velocities) {
        if (lo..hi).contains(&x.x) && (lo..hi).contains(&x.y) {
            let (sn, cs) = (k * x.y).sin_cos();
            (ss, sc, cc) = (ss + sn * sn, sc + sn * cs, cc + cs * cs);
            let u = v.x - stream;
            (vs, vc) = (vs + u * sn, vc + u * cs);
            transverse = transverse.max(v.y.abs());
        }
    }
    let det = ss * cc - sc * sc;
    let (a, b) = ((vs * cc - vc * sc) / det, (vc * ss - vs * sc) / det);
    let exact = U * (-NU * k * k * t).exp();
    (a.hypot(b) / exact, transverse / U)
}

/// The contract over `subjects`, WCSPH and DFSPH: the wave of `scene_of`
/// (its pressure line given) at most 1 % off the exact amplitude, its
/// transverse speed at most 5e-3 U ([`decay`]'s other arguments).
pub fn decays_exactly(
    what: &str,
    subjects: &[Subject],
    scene_of: fn(&str) -> Scene,
    periodic: bool,
    stream: f64,
) {
    for subject in subjects {
        for (name, pressure) in [("wcsph", WCSPH), ("dfsph", DFSPH)] {
            let (ratio, transverse) = decay(subject, &scene_of(pressure), periodic, stream);
            let label = format!("{what}, {} {name}", subject.label);
            eprintln!("{label}: amplitude / exact {ratio:.5}, transverse {transverse:.2e} U");
            assert!(
                (ratio - 1.0).abs() <= 0.01,
                "{label}: amplitude / exact = {ratio}"
            );
            assert!(
                transverse <= 5e-3,
                "{label}: transverse velocity {transverse} U"
            );
        }
    }
}

#[test]
fn morris_viscosity_decays_the_shear_wave_at_the_exact_rate() {
    decays_exactly("shear wave, Morris", &backends::all(), scene, false, 0.0);
}

#[test]
fn mueller_viscosity_on_the_shear_wave_is_reported() {
    // Mueller et al.'s Laplacian-kernel viscosity at the same kinematic
    // viscosity (mu = rho0 nu), measured, not held to the target.
    let mut s = scene(WCSPH);
    s.physics.viscosity = ViscositySpec::Mueller { mu: 1000.0 * NU };
    let (ratio, transverse) = decay(&backends::all()[0], &s, false, 0.0);
    eprintln!(
        "shear wave, Mueller, wcsph: amplitude / exact {ratio:.5}, transverse {transverse:.2e} U"
    );
    assert!(ratio.is_finite() && transverse.is_finite());
}
