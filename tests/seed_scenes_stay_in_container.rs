//! Contract: each of the write-up's configurations (seed-1, seed-2, seed-3)
//! and each gravity variant of seed-1 runs 2000 steps at the original
//! program's dt = 0.02 with every value finite, every particle inside its
//! circular container (phi >= 0), and densities within a stated band.
//!
//! The bands are the physics of the original constants, measured and then
//! bounded with margin: seed-1 and its variants settle at 10.0 to 10.4
//! (11.4 under gravity 4); seed-2 at 9.9 to 12.0; seed-3, whose h = 0.3 is
//! below its spacing 0.7 (isolated particles have density m W(0) = 10.6 >
//! rho0), packs against the wall under its soft penalty to 18.6.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph::core::StepStats;
use sph::core::geometry::Sdf;
use sph::core::scene::Scene;
use sph::{Backend, Precision, SolverBuilder};

fn run(name: &str, band: (f64, f64)) -> StepStats {
    let scene = Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap();
    let sdf = scene.boundary.geometry.build::<f64, 2>().unwrap();
    let mut solver = SolverBuilder::new(Backend::Rayon, Precision::F64)
        .build::<2>(&scene)
        .unwrap();
    for _ in 0..2000 {
        solver.step().unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let s = solver.snapshot().unwrap();
    assert_eq!(s.step, 2000);
    for k in 0..s.len() {
        let (x, v) = (s.positions[k], s.velocities[k]);
        assert!(
            x.iter().chain(v.iter()).all(|c| c.is_finite()),
            "{name}: particle {k} not finite"
        );
        let phi = sdf.distance(&x);
        assert!(
            phi >= 0.0,
            "{name}: particle {k} at {x:?} is outside the container (phi = {phi:e})"
        );
        let rho = s.densities[k];
        assert!(
            rho >= band.0 && rho <= band.1,
            "{name}: particle {k} density {rho} outside [{}, {}]",
            band.0,
            band.1
        );
        assert!(s.pressures[k].is_finite());
    }
    let stats = solver.stats();
    assert_eq!(stats.particles_outside, 0);
    stats
}

#[test]
fn seed_1_stays_in_its_container() {
    run("seed-1", (9.5, 11.0));
}

#[test]
fn seed_2_stays_in_its_container() {
    run("seed-2", (9.5, 13.0));
}

#[test]
fn seed_3_stays_in_its_container() {
    let stats = run("seed-3", (10.0, 20.0));
    // The guard does real work here: the original penalty (k_s = 100) cannot
    // hold a 30-layer column; recorded, not hidden.
    assert!(stats.guard_activations > 0);
}

#[test]
fn seed_1_gravity_variants_stay_in_their_container() {
    run("seed-1-gravity-down", (9.5, 11.0));
    run("seed-1-gravity-strong", (9.5, 12.5));
    run("seed-1-gravity-sideways", (9.5, 11.0));
    run("seed-1-gravity-diagonal", (9.5, 11.0));
}
