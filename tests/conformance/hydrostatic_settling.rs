//! Contract: a short, coarse version of `hydrostatic-2d` (50 x 25
//! particles, damped to rest by 0.5 s, then 0.25 s undamped) settles to the
//! hydrostatic pressure on every backend: relative L2 error of the
//! time-averaged pressure and the bottom layer's error within the
//! validation's targets (2 %), density within 1 % below h of the surface,
//! no particle outside. The long runs at the shipped resolution, with
//! their energy bound, are tests/hydrostatic_tank.rs.

use super::backends::{self, builtin};
use sph::core::scene::Scene;
use sph::validation::hydrostatic_error;

fn short_tank() -> Scene {
    let mut scene = sph::scenes::resized(&builtin("hydrostatic-2d"), 1250);
    if let Some(d) = &mut scene.physics.damping {
        d.until = 0.5;
    }
    scene.time.duration = 0.75;
    scene
}

#[test]
fn a_short_tank_settles_to_the_hydrostatic_pressure() {
    let scene = short_tank();
    assert_eq!(scene.particle_count(), 1250);
    for subject in backends::all() {
        let mut solver = subject.builder.build::<2>(&scene).unwrap();
        let m = hydrostatic_error(solver.as_mut(), &scene, 0.25).unwrap();
        eprintln!("{}: {m:?}", subject.label);
        assert_eq!(m.outside, 0, "{}: particles left the tank", subject.label);
        assert!(m.l2_all <= 0.02, "{}: L2 {}", subject.label, m.l2_all);
        assert!(
            m.bottom.abs() <= 0.02,
            "{}: bottom {}",
            subject.label,
            m.bottom
        );
        assert!(
            m.density <= 0.01,
            "{}: density {}",
            subject.label,
            m.density
        );
    }
}
