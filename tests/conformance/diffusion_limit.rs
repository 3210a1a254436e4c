//! Contract: the continuity density's diffusion (Molteni & Colagrossi
//! 2009) steps stably wherever the CFL step is used, however large the
//! particles' volumes `m / rho` against their spacing
//! ([`sph::core::diffusion_time_step`]).
//!
//! The case: a periodic box at rest with no gravity, each particle's mass
//! twelve times its lattice cell's at rest density, the continuity
//! densities set just above rest density with a 1 % checkerboard (a
//! checkerboard on a periodic lattice exerts no pressure force, so nothing
//! moves). The diffusion's stiffness `k = D sum_j m_j / rho_j |gf_ij|` is
//! then twelve times a settled fluid's, as where the Lobovsky dam break at
//! H/160 packed its jet into the tank's top corner (47 neighbours within
//! the support, nine particles on the corner point, at a hundredth of rest
//! density); there, at step 12619, the diffusion diverged to a density of
//! -689 kg/m^3. At the sound speed's step `k dt` is about 4 here, where
//! the explicit update amplifies the checkerboard each step; with the
//! limit the step is `l_delta / k_max` and each step is a convex
//! combination of the densities.
//!
//! On every backend: the step is below half the sound speed's (the limit
//! binds), after 100 steps the checkerboard's amplitude is below half its
//! start, and every density stays within the start's range.

use super::backends;
use sph::core::scene::Scene;

/// Particles per side, lattice spacing (m), rest density.
const N: u64 = 24;
const DX: f64 = 0.01;
const RHO0: f64 = 1000.0;
/// Each particle's mass over its lattice cell's at rest density, and the
/// checkerboard's relative amplitude about 1.01 rest densities.
const PACKED: f64 = 12.0;
const CHECKER: f64 = 0.01;

fn scene() -> Scene {
    let side = N as f64 * DX;
    let toml = format!(
        r#"
name = "expanded-box"
dimension = 2
[[fluid]]
origin = [{o}, {o}]
counts = [{N}, {N}]
spacing = {DX}
density = {dense}
[physics]
smoothing_length = {h}
rest_density = {RHO0}
gravity = [0.0, 0.0]
kernels = {{ density = "wendland-c2", pressure = "wendland-c2", viscosity = "wendland-c2" }}
pressure_form = "symmetric"
eos = {{ type = "tait", sound_speed = 10.0, gamma = 7.0, clamp_negative = true }}
viscosity = {{ type = "none" }}
density = {{ type = "continuity", delta = 0.1 }}
[boundary]
geometry = {{ type = "inside-box", center = [{c}, {c}], half_extents = [1.0, 1.0] }}
model = {{ type = "none" }}
[time]
duration = 1.0
step = {{ type = "cfl", dt_min = 1e-9, dt_max = 1.0 }}
[domain]
lower = [0.0, 0.0]
upper = [{side}, {side}]
periodic = [true, true]
"#,
        o = DX / 2.0,
        h = 2.6 * DX,
        c = side / 2.0,
        dense = PACKED * RHO0,
    );
    Scene::from_toml_str(&toml).unwrap_or_else(|e| panic!("{e}"))
}

/// The checkerboard's sign at `x`: +1 or -1 by the lattice cell's parity.
fn parity(x: &[f64]) -> f64 {
    let (i, j) = ((x[0] / DX).floor() as i64, (x[1] / DX).floor() as i64);
    if (i + j) % 2 == 0 { 1.0 } else { -1.0 }
}

/// The amplitude of the checkerboard in `densities`: the mean of `(rho -
/// mean) * parity`.
fn amplitude(positions: &[nalgebra::SVector<f64, 2>], densities: &[f64]) -> f64 {
    let n = densities.len() as f64;
    let mean = densities.iter().sum::<f64>() / n;
    positions
        .iter()
        .zip(densities)
        .map(|(x, r)| (r - mean) * parity(x.as_slice()))
        .sum::<f64>()
        / n
}

#[test]
fn the_density_diffusion_steps_stably_where_the_density_has_expanded() {
    let scene = scene();
    // The sound speed's step: lambda_v h / c0.
    let acoustic = 0.4 * scene.physics.smoothing_length / 10.0;
    for subject in backends::all() {
        let label = &subject.label;
        let mut solver = subject.builder.build::<2>(&scene).unwrap();
        let mut state = solver.save_state().unwrap();
        for (x, r) in state.positions.iter().zip(state.densities.iter_mut()) {
            // Rounded to f32, which every precision's state holds exactly.
            *r = f64::from((RHO0 * (1.01 + CHECKER * parity(x.as_slice()))) as f32);
        }
        let (lo, hi) = state
            .densities
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
        let start = amplitude(&state.positions, &state.densities);
        solver.restore_state(&state).unwrap();
        let mut dt_max: f64 = 0.0;
        for _ in 0..100 {
            let s = solver
                .step()
                .unwrap_or_else(|e| panic!("{label}: the diffusion diverged: {e}"));
            dt_max = dt_max.max(s.dt);
        }
        let snap = solver.snapshot().unwrap();
        let end = amplitude(&snap.positions, &snap.densities);
        eprintln!(
            "{label}: checkerboard {start:.4e} -> {end:.4e} kg/m^3 in 100 steps, dt at most {dt_max:.3e} s (sound speed's {acoustic:.3e})"
        );
        assert!(
            dt_max < 0.5 * acoustic,
            "{label}: the step {dt_max:.3e} s is not limited below the sound speed's {acoustic:.3e} s"
        );
        assert!(
            end.abs() < 0.5 * start.abs(),
            "{label}: the checkerboard went from {start:.4e} to {end:.4e}"
        );
        for (k, r) in snap.densities.iter().enumerate() {
            // Each step is a convex combination of the densities (`k dt <=
            // 1`); f32 sums may round a little outside the start's range.
            let slack = hi
                * if subject.epsilon_ratio() > 1.0 {
                    1e-5
                } else {
                    1e-12
                };
            assert!(
                r.is_finite() && *r >= lo - slack && *r <= hi + slack,
                "{label}: particle {k}'s density {r} left the start's range [{lo}, {hi}]"
            );
        }
    }
}
