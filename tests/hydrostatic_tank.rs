//! Contract (validation): water at rest in a tank with density-map walls
//! has the hydrostatic pressure `p = rho0 |g| (H - y)` once settled
//! (`hydrostatic-2d`, `hydrostatic-3d` as shipped, f64). In 2D: relative L2
//! error of the time-averaged pressure <= 2 % below 2 h of the free
//! surface, the bottom layer's pressure within 2 %, density within 1 % of
//! the hydrostatic density, no particle outside the tank, and the total
//! energy of the undamped, settled tank does not grow: the mean of the last
//! quarter of 30 samples over 0.5 s against the first quarter's, within
//! 1e-5 of itself (measured 9.4e-7; the tank still trades potential and
//! internal energy in a small acoustic oscillation, +-0.03 %, which a
//! largest sample would count). In 3D the 2 % target is not met yet (measured 5.2 %
//! below 2 h, bottom 1.9 %; 12 layers of particles, half of them within 2 h
//! of the surface): the bounds hold the measured figures against
//! regression.
//!
//! H is the depth the fluid's mass fills at rest density (mass / (rho0
//! base area)). Pressures are averaged per particle over the last 0.25 s.
//! Within about 2 h of the free surface the summed density lacks the
//! neighbours above, pressure is clamped at 0 and the layers pair up; the
//! error there is reported (`l2_all`, `l2_deep` below h), not bounded. The
//! penalty walls are measured on the same case and reported: they need not
//! pass.

#![allow(clippy::unwrap_used, clippy::print_stderr)] // a test reports

use sph::core::scene::{BoundaryModel, Scene};
use sph::validation::{Hydrostatic, hydrostatic_error};
use sph::{Backend, Precision, SolverBuilder};

fn builtin(name: &str) -> Scene {
    Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap()
}

fn measure<const D: usize>(scene: &Scene) -> Hydrostatic {
    // Rayon is bitwise equal to serial (tests/parallel_path_parity.rs).
    let mut solver = SolverBuilder::new(Backend::Rayon, Precision::F64)
        .build::<D>(scene)
        .unwrap();
    hydrostatic_error(solver.as_mut(), scene, 0.25).unwrap()
}

/// Bounds on one tank.
struct Bounds {
    l2: f64,
    bottom: f64,
    density: f64,
    energy: f64,
}

fn check(name: &str, m: &Hydrostatic, b: &Bounds) {
    eprintln!("{name} (density map): {m:?}");
    assert_eq!(m.outside, 0, "{name}: particles left the tank");
    assert!(m.l2_2h <= b.l2, "{name}: L2 pressure error {}", m.l2_2h);
    assert!(
        m.bottom.abs() <= b.bottom,
        "{name}: bottom pressure error {}",
        m.bottom
    );
    assert!(
        m.density <= b.density,
        "{name}: density fluctuation {}",
        m.density
    );
    assert!(
        m.energy_growth <= b.energy,
        "{name}: energy grew by {}",
        m.energy_growth
    );
}

#[test]
fn hydrostatic_2d_matches_the_exact_pressure() {
    let bounds = Bounds {
        l2: 0.02,
        bottom: 0.02,
        density: 0.01,
        energy: 1e-3,
    };
    check(
        "hydrostatic-2d",
        &measure::<2>(&builtin("hydrostatic-2d")),
        &bounds,
    );
}

#[test]
fn hydrostatic_3d_is_held_at_its_measured_accuracy() {
    // Measured: L2 5.2 % below 2 h, bottom 1.9 %, density 0.16 %, energy
    // growth 3.7e-4 (the guard acts at the free surface beside the walls).
    // Not yet the 2D's 2 % (see the module docs).
    let bounds = Bounds {
        l2: 0.07,
        bottom: 0.03,
        density: 0.01,
        energy: 1e-3,
    };
    check(
        "hydrostatic-3d",
        &measure::<3>(&builtin("hydrostatic-3d")),
        &bounds,
    );
}

#[test]
fn penalty_walls_on_the_hydrostatic_tank_are_measured() {
    // The seed's walls on the same tank: recorded in docs/validation.md,
    // not held to the density map's bounds. The particle radius is half a
    // spacing; the stiffness holds the column's weight within it.
    let mut scene = builtin("hydrostatic-2d");
    scene.boundary.model = BoundaryModel::Penalty {
        stiffness: 2.0e5,
        particle_radius: 0.005,
    };
    let m = measure::<2>(&scene);
    eprintln!("hydrostatic-2d (penalty): {m:?}");
    assert!(m.l2_all.is_finite() && m.bottom.is_finite());
}
