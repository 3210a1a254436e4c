//! Contract: DFSPH keeps its contracts on every backend (serial f64, rayon
//! f32, the GPU): each step's solves reach their tolerances (the density
//! solve's error, the compression the step leaves, at most
//! `max_density_error`; the divergence solve's at most
//! `max_divergence_error`) and report them; and the hard cases of issue
//! 16 end finite and inside their containers: the dam break's fast
//! impact on the far wall, every particle in one cell, a thin film
//! falling on the floor, and CFL factor 0.6.

use super::backends;
use super::hard_cases::{at_half_resolution, runs_soundly, sound};
use sph::core::StepStats;
use sph::core::scene::{PressureSolver, Scene, TimeStep};
use sph_test_support::scenes::small_dfsph_tank as small_tank;

/// The tolerances of a DFSPH scene.
fn tolerances(scene: &Scene) -> (f64, f64) {
    match scene.physics.pressure {
        PressureSolver::Dfsph {
            max_density_error,
            max_divergence_error,
            ..
        } => (max_density_error, max_divergence_error),
        PressureSolver::StateEquation => panic!("{}: not a DFSPH scene", scene.name),
    }
}

/// Both solves of a step converged, to errors within their tolerances.
fn solved(scene: &Scene, stats: &StepStats, what: &str) {
    let (density, divergence) = tolerances(scene);
    // The GPU compares in f32: its error may exceed the f64 tolerance by
    // the tolerance's rounding to f32.
    let slack = 1.0 + 1e-6;
    for (solve, tol, name) in [
        (stats.density_solve, density, "density"),
        (stats.divergence_solve, divergence, "divergence"),
    ] {
        assert!(
            solve.converged && solve.iterations >= 1 && solve.error <= tol * slack,
            "{what} step {}: {name} solve {solve:?}, tolerance {tol:e}",
            stats.step
        );
    }
}

/// dam-break-2d-dfsph at half its resolution (20 x 40 particles).
fn coarse_dam_break() -> Scene {
    at_half_resolution("dam-break-2d-dfsph")
}

#[test]
fn every_step_reaches_both_tolerances_on_every_backend() {
    let scene = small_tank();
    for subject in backends::all() {
        let mut s = subject.builder.build::<2>(&scene).unwrap();
        let label = format!("small tank ({})", subject.label);
        for _ in 0..30 {
            let stats = s.step().unwrap_or_else(|e| panic!("{label}: {e}"));
            solved(&scene, &stats, &label);
            assert_eq!(
                stats.iterations,
                stats.density_solve.iterations + stats.divergence_solve.iterations
            );
        }
        let stats = s.stats();
        assert_eq!(stats.unconverged_solves, 0, "{label}");
        sound(&scene, &s.snapshot().unwrap(), &subject, &label);
    }
}

#[test]
fn the_dam_breaks_fast_impact_on_the_far_wall() {
    // The surge reaches the far wall (x = 8 a) at t ~ 0.39 s.
    runs_soundly::<2>(&coarse_dam_break(), 0.5, 5, "dfsph impact");
}

#[test]
fn every_particle_in_one_cell() {
    // 10 x 10 particles h / 40 apart in the tank: every pair at the
    // kernel's centre, densities 100 times rho0 at the start.
    let mut scene = small_tank();
    let dx = scene.physics.smoothing_length / 40.0;
    scene.fluid[0].counts = vec![10, 10];
    scene.fluid[0].spacing = dx;
    scene.fluid[0].origin = vec![0.5, 0.3];
    runs_soundly::<2>(&scene, 0.2, 4, "dfsph one cell");
}

#[test]
fn a_thin_film_falls_on_the_floor() {
    // Two rows of particles 0.2 m above the floor of the tank: a film
    // with no bulk under it, impacting at 2 m/s.
    let mut scene = small_tank();
    scene.fluid[0].counts = vec![20, 2];
    scene.fluid[0].origin = vec![0.025, 0.2];
    runs_soundly::<2>(&scene, 0.4, 4, "dfsph thin film");
}

#[test]
fn cfl_factor_0_6() {
    let mut scene = coarse_dam_break();
    if let TimeStep::Cfl { lambda_v, .. } = &mut scene.time.step {
        *lambda_v = 0.6;
    }
    runs_soundly::<2>(&scene, 0.3, 3, "dfsph CFL 0.6");
}
