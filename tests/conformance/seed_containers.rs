//! Contract: each of the write-up's configurations (seed-1, seed-2, seed-3)
//! and each gravity variant of seed-1 runs 2000 steps at the original
//! program's dt = 0.02 on every backend (rayon f64 and f32, the GPU) with
//! every value finite, every particle inside its circular container
//! (`phi >= 0`, in f32 to within the rounding of its coordinates; the
//! solver's own count of particles outside is 0, in f32 at most those that
//! close to the wall),
//! and densities within a stated band. 2000 steps are each scene's whole
//! duration, and the non-penetration guard acts on fewer than
//! `builtin_scenes_run::GUARD_SHARE` of the particle-steps: this module is
//! also those scenes' run to their end that `builtin_scenes_run` asks of
//! every built-in scene (it leaves them out of CI rather than run them
//! twice).
//!
//! The bands are the physics of the original constants, measured and then
//! bounded with margin: seed-1 and its variants settle at 10.0 to 10.4
//! (11.4 under gravity 4); seed-2 at 9.9 to 12.0; seed-3, whose h = 0.3 is
//! below its spacing 0.7 (isolated particles have density m W(0) = 10.6 >
//! rho0), packs against the wall under its soft penalty to 18.6.

use super::backends::{self, builtin};
use crate::builtin_scenes_run::{GUARD_SHARE, guard_share};
use sph::core::StepStats;
use sph::core::geometry::Sdf;
use sph::core::scene::TimeStep;
use sph::{Backend, Precision, SolverBuilder};

fn run(name: &str, band: (f64, f64)) -> StepStats {
    let mut last = StepStats::default();
    let subjects = std::iter::once(SolverBuilder::new(Backend::Rayon, Precision::F64))
        .chain(backends::all().into_iter().skip(1).map(|s| s.builder));
    for builder in subjects {
        let label = format!("{name} ({} {:?})", builder.backend, builder.precision);
        last = run_on(&builder, name, &label, band);
    }
    last
}

/// 2000 steps of `name` on `builder`. An f32 particle the guard put on the
/// wall (phi = 0 in f32) may lie inside the solid in f64 by a few units in
/// the last place of its coordinates (seed-3's circle is 15 m from the
/// origin: 1.3e-6 m measured): the container is checked to within that
/// ([`backends::position_tolerance`]), and the solver's own count of
/// particles inside the solid (taken in its precision) may include only
/// particles that close to the wall.
fn run_on(builder: &SolverBuilder, name: &str, label: &str, band: (f64, f64)) -> StepStats {
    let mut near_wall = 0;
    let scene = builtin(name);
    let sdf = scene.boundary.geometry.build::<f64, 2>().unwrap();
    let mut solver = builder.build::<2>(&scene).unwrap();
    solver
        .steps(2000, None)
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    let s = solver.snapshot().unwrap();
    let name = label;
    assert_eq!(s.step, 2000);
    for k in 0..s.len() {
        let (x, v) = (s.positions[k], s.velocities[k]);
        assert!(
            x.iter().chain(v.iter()).all(|c| c.is_finite()),
            "{name}: particle {k} not finite"
        );
        let phi = sdf.distance(&x);
        let tolerance = backends::position_tolerance(builder.precision, x.as_slice());
        assert!(
            phi >= -tolerance,
            "{name}: particle {k} at {x:?} is outside the container (phi = {phi:e})"
        );
        near_wall += u64::from(phi < tolerance);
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
    // 2000 steps of the scene's dt are its duration (the solver's own sum
    // of the steps carries its precision's rounding: 39.9999991 in f32).
    let TimeStep::Fixed { dt } = scene.time.step else {
        panic!("{name}: the write-up's scenes take the original fixed dt")
    };
    assert!(
        (2000.0 * dt - scene.time.duration).abs() <= 1e-9 * scene.time.duration,
        "{name}: 2000 steps of {dt} s are not the scene's duration {}",
        scene.time.duration
    );
    let share = guard_share(&stats, s.len());
    assert!(
        share < GUARD_SHARE,
        "{name}: the guard acted on {:.1} % of particle-steps",
        100.0 * share
    );
    if builder.precision == Precision::F64 {
        assert_eq!(stats.particles_outside, 0, "{name}");
    } else {
        assert!(
            stats.particles_outside <= near_wall,
            "{name}: {} outside, {near_wall} within rounding of the wall",
            stats.particles_outside
        );
    }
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
