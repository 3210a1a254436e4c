//! Contract: every built-in scene parses, validates and runs its whole
//! duration on rayon (f32) and on the GPU, with finite state, every particle
//! inside its geometry and the non-penetration guard acting on fewer than
//! `GUARD_SHARE` of the particle-steps (the share at which `sph run` warns
//! that the run is unstable). In the normal test command a scene of more
//! than `FULL_IN_CI` particles runs its first `CI_STEPS` steps; the test
//! marked `#[ignore]` runs every scene to its end. The list of built-in
//! scenes is the one DESIGN section 9 names.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph::core::scene::Scene;
use sph::core::{Solver, StepStats};
use sph::{AnySolver, Backend, Precision, SolverBuilder};

/// Scenes up to this many particles run to their end in every test run.
const FULL_IN_CI: u64 = 1_000;

/// Steps that larger scenes take in the normal test command.
const CI_STEPS: u64 = 500;

/// The guard's share of particle-steps above which a run counts as
/// unstable (`sph run` warns at 10 % over a frame interval).
const GUARD_SHARE: f64 = 0.10;

#[test]
fn the_builtin_list_is_complete() {
    let names: Vec<_> = sph::scenes::names().collect();
    for want in [
        "seed-1",
        "seed-2",
        "seed-3",
        "seed-1-gravity-down",
        "seed-1-gravity-strong",
        "seed-1-gravity-sideways",
        "seed-1-gravity-diagonal",
        "dam-break-2d",
        "hydrostatic-2d",
        "hydrostatic-3d",
        "bowl-3d",
        "dam-break-3d",
        "seed-40k",
    ] {
        assert!(names.contains(&want), "missing built-in scene {want}");
    }
}

#[test]
fn seed_40k_has_the_write_ups_gpu_size() {
    let scene = Scene::from_toml_str(sph::scenes::builtin("seed-40k").unwrap()).unwrap();
    assert_eq!(scene.particle_count(), 40_000);
}

#[test]
fn every_builtin_scene_runs_on_rayon() {
    run_all(Backend::Rayon, Length::Ci);
}

#[test]
fn every_builtin_scene_runs_on_the_gpu() {
    run_all(Backend::Gpu, Length::Ci);
}

#[test]
#[ignore = "every built-in scene to its end on rayon: minutes (the closing note reports it)"]
fn every_builtin_scene_completes_its_duration_on_rayon() {
    run_all(Backend::Rayon, Length::Full);
}

#[test]
#[ignore = "every built-in scene to its end on the GPU: on lavapipe half an hour (the closing note reports it)"]
fn every_builtin_scene_completes_its_duration_on_the_gpu() {
    run_all(Backend::Gpu, Length::Full);
}

/// How far each scene runs.
#[derive(Clone, Copy)]
enum Length {
    /// To the end where the scene has at most [`FULL_IN_CI`] particles,
    /// else [`CI_STEPS`] steps.
    Ci,
    /// To the end.
    Full,
}

fn run_all(backend: Backend, length: Length) {
    for (name, text) in sph::scenes::BUILTIN {
        let scene = Scene::from_toml_str(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&scene.name, name, "file and registry names differ");
        assert!(!scene.description.is_empty(), "{name} has no description");
        let steps = match length {
            Length::Ci if scene.particle_count() > FULL_IN_CI => CI_STEPS,
            _ => u64::MAX,
        };
        let built = SolverBuilder::new(backend, Precision::F32).build_any(&scene);
        let what = format!("{name} on {backend:?}");
        let solver = if backend == Backend::Gpu {
            match sph_test_support::gpu::or_skip(built, "the built-in scenes on the GPU") {
                Some(s) => s,
                None => return,
            }
        } else {
            built.unwrap_or_else(|e| panic!("{what}: {e}"))
        };
        let start = std::time::Instant::now();
        let (stats, n) = match solver {
            AnySolver::D2(mut s) => run(&mut *s, scene.time.duration, steps, &what),
            AnySolver::D3(mut s) => run(&mut *s, scene.time.duration, steps, &what),
        };
        eprintln!(
            "{what}: {} steps to t = {:.4} of {} in {:.1} s; max density error {:.3}; guard {}",
            stats.step,
            stats.time,
            scene.time.duration,
            start.elapsed().as_secs_f64(),
            stats.max_density_error,
            stats.guard_activations,
        );
        if steps == u64::MAX {
            assert!(
                stats.time >= scene.time.duration * (1.0 - 1e-9),
                "{what}: stopped at t = {}",
                stats.time
            );
        } else {
            assert_eq!(stats.step, steps, "{what}: took {} steps", stats.step);
        }
        assert_eq!(
            stats.particles_outside, 0,
            "{what}: particles left the geometry"
        );
        let share = stats.guard_activations as f64 / (stats.step.max(1) as f64 * n as f64);
        assert!(
            share < GUARD_SHARE,
            "{what}: the guard acted on {:.1} % of particle-steps",
            100.0 * share
        );
    }
}

/// Runs `solver` to `duration` or for `steps` steps, whichever comes
/// first, checking the state's finiteness at the end; returns the last
/// step's statistics and the particle count.
fn run<const D: usize>(
    solver: &mut dyn Solver<D>,
    duration: f64,
    steps: u64,
    what: &str,
) -> (StepStats, usize) {
    let stats = solver
        .steps(steps, Some(duration))
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let snap = solver.snapshot().unwrap_or_else(|e| panic!("{what}: {e}"));
    let finite = snap
        .positions
        .iter()
        .chain(&snap.velocities)
        .all(|v| v.iter().all(|x| x.is_finite()));
    assert!(finite, "{what}: state not finite");
    (stats, solver.len())
}
