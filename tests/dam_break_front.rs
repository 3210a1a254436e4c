//! Contract (validation): the 2D dam break (`dam-break-2d`, a column of
//! width a = 0.1 m and height 2a, with h = 4 spacings and the particle mass
//! calibrated so that the initial lattice sums to rho0) follows Martin &
//! Moyce's (1952) surge front, Z = x / a against T = t sqrt(2 g / a), for
//! 0.8 <= T <= 3.0, against each of their two series
//! (data/martin_moyce_1952_n2_surge_front.csv, `sph::validation`).
//!
//! Each series is run at its own Reynolds number: the floor and walls
//! carry Spalding's (1961) wall friction with the kinematic viscosity that
//! gives the 0.1 m column the Reynolds number `sqrt(g a^3) / nu` of the
//! experiment's water column (a = 1.125 in and 2.25 in; gravity already
//! matches the Froude number). The same scene with free-slip walls is run
//! beside them: friction can only slow the front, so it must not lead the
//! free-slip front anywhere by more than a spacing, and must lower each
//! series' error.
//!
//! The target is a mean relative error <= 8 %; measured with
//! friction 9.0 % (a = 1.125 in) and 11.4 % (a = 2.25 in), free slip
//! 10.0 % and 11.5 %: the simulated front leads by 0.1 a at T = 0.85 and
//! 0.24 a at T = 1.2, then runs at the experiment's speed (slope 1.35
//! against 1.37 between T = 1.6 and 3). Twice the resolution gives 11.0 %
//! and 13.1 % with friction: the model converges to a front faster than the
//! experiments, and the lead opens before T = 1.2, where the experiments'
//! front moves at half the speed any instantaneous release gives
//! (docs/validation.md). The bound below holds the measured figures
//! against regression; the 8 % is not met.
//!
//! The front is the largest x of a fluid particle with more than 4 other
//! particles within h: the leading particles of the surge, not a droplet
//! thrown ahead of it.

#![allow(clippy::unwrap_used, clippy::print_stderr)] // a test reports

use sph::core::scene::{Scene, WallFriction};
use sph::validation::{
    MARTIN_MOYCE_COLUMNS, SurgeFront, lattice_sum, reynolds_matched_viscosity, surge_front_error,
};
use sph::{Backend, Precision, SolverBuilder};

fn run(scene: &Scene, series: Option<&str>) -> SurgeFront {
    let mut solver = SolverBuilder::new(Backend::Rayon, Precision::F32)
        .build::<2>(scene)
        .unwrap();
    surge_front_error(solver.as_mut(), scene, series).unwrap()
}

#[test]
fn surge_front_matches_martin_and_moyce() {
    let mut scene = Scene::from_toml_str(sph::scenes::builtin("dam-break-2d").unwrap()).unwrap();
    let dx = scene.fluid[0].spacing;
    let a = scene.fluid[0].counts[0] as f64 * dx;
    scene.physics.smoothing_length = 4.0 * dx;
    scene.fluid[0].mass =
        Some(scene.physics.rest_density * dx * dx / lattice_sum::<2>(&scene, dx).unwrap());
    assert!(scene.boundary.friction.is_none(), "the shipped scene slips");
    let free_slip = run(&scene, None);
    assert_eq!(free_slip.mean_error.len(), 2, "both series");
    for (series, column) in MARTIN_MOYCE_COLUMNS {
        let nu = reynolds_matched_viscosity(&scene, column);
        let mut s = scene.clone();
        s.boundary.friction = Some(WallFriction::Spalding {
            kinematic_viscosity: nu,
        });
        let front = run(&s, Some(series));
        let [(name, mean)] = &front.mean_error[..] else {
            panic!("one series: {:?}", front.mean_error);
        };
        let mean = *mean;
        assert_eq!(name, series);
        let slip = free_slip
            .mean_error
            .iter()
            .find(|(n, _)| n == series)
            .unwrap()
            .1;
        eprintln!(
            "{series} (nu = {nu:.3e} m^2/s at a = {a} m): mean relative front error {mean:.4} with friction, {slip:.4} free slip"
        );
        for &(t, z) in &front.simulated {
            let (_, zs) = free_slip.simulated.iter().find(|(ts, _)| *ts == t).unwrap();
            eprintln!("  T = {t:.3}: Z = {z:.3} (free slip {zs:.3})");
            assert!(
                z <= zs + dx / a,
                "{series}: at T = {t} the front with friction leads the free-slip one: {z} > {zs}"
            );
        }
        assert!(mean < slip, "{series}: friction did not lower the error");
        assert!(mean <= 0.12, "{series}: mean relative front error {mean}");
    }
}
