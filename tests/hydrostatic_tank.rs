//! Contract (validation): water at rest in a tank with density-map walls
//! has the hydrostatic pressure `p = rho0 |g| (H - y)` once settled
//! (`hydrostatic-2d`, `hydrostatic-3d` as shipped, f64). In 2D: relative L2
//! error of the time-averaged pressure <= 2 % below 2 h of the free
//! surface, the bottom layer's pressure within 2 %, density within 1 % of
//! the hydrostatic density, no particle outside the tank, and the total
//! energy of the undamped, settled tank grows by at most 1e-3 of itself
//! over 0.5 s (measured 2.3e-4: the walls' hydrostatic term is not derived
//! from a potential). In 3D the 2 % target is not met yet (measured 5.2 %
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

use sph::core::Snapshot;
use sph::core::eos::EosSpec;
use sph::core::geometry::SdfSpec;
use sph::core::scene::{BoundaryModel, Scene};
use sph::{Backend, Precision, SolverBuilder};

/// What one settled tank measured.
#[derive(Debug)]
struct Measured {
    /// Relative L2 pressure error below h of the surface.
    l2_deep: f64,
    /// Relative L2 pressure error over every particle.
    l2_all: f64,
    /// Relative L2 pressure error below 2 h of the surface.
    l2_2h: f64,
    /// Bottom layer: relative pressure error.
    bottom: f64,
    /// Largest |rho - rho_hydrostatic| / rho0 below h of the surface.
    density: f64,
    /// Relative growth of the total energy over the undamped part.
    energy_growth: f64,
    /// Particles outside the tank at the end.
    outside: u64,
}

fn builtin(name: &str) -> Scene {
    Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap()
}

/// Kinetic, potential and internal (Tait, clamped) energy.
fn energy<const D: usize>(scene: &Scene, masses: &[f64], s: &Snapshot<D>) -> f64 {
    let ph = &scene.physics;
    let rho0 = ph.rest_density;
    let EosSpec::Tait {
        sound_speed, gamma, ..
    } = ph.eos
    else {
        panic!("the hydrostatic scenes use Tait");
    };
    let b = rho0 * sound_speed * sound_speed / gamma;
    // u(rho) = int_rho0^rho p / rho'^2 drho', zero below rho0 (p clamped).
    let internal = |rho: f64| {
        if rho <= rho0 {
            0.0
        } else {
            b / (rho0.powf(gamma) * (gamma - 1.0))
                * (rho.powf(gamma - 1.0) - rho0.powf(gamma - 1.0))
                + b * (1.0 / rho - 1.0 / rho0)
        }
    };
    (0..s.len())
        .map(|i| {
            let g: f64 = (0..D).map(|k| ph.gravity[k] * s.positions[i][k]).sum();
            masses[i] * (0.5 * s.velocities[i].norm_squared() - g + internal(s.densities[i]))
        })
        .sum()
}

fn measure<const D: usize>(scene: &Scene) -> Measured {
    // Rayon is bitwise equal to serial (tests/parallel_path_parity.rs).
    let mut solver = SolverBuilder::new(Backend::Rayon, Precision::F64)
        .build::<D>(scene)
        .unwrap();
    let ph = &scene.physics;
    let (rho0, g, h) = (ph.rest_density, -ph.gravity[1], ph.smoothing_length);
    let SdfSpec::InsideBox { half_extents, .. } = &scene.boundary.geometry else {
        panic!("the hydrostatic scenes are boxes");
    };
    let base: f64 = (0..D)
        .filter(|&k| k != 1)
        .map(|k| 2.0 * half_extents[k])
        .product();
    let masses = scene.particles::<f64, D>().masses;
    let depth = masses.iter().sum::<f64>() / (rho0 * base);
    let EosSpec::Tait {
        sound_speed, gamma, ..
    } = ph.eos
    else {
        panic!("the hydrostatic scenes use Tait");
    };
    let b = rho0 * sound_speed * sound_speed / gamma;
    let damped_until = ph.damping.map_or(0.0, |d| d.until);
    let end = scene.time.duration;
    let window = 0.25;
    solver.advance_to(damped_until).unwrap();
    let e0 = energy(scene, &masses, &solver.snapshot().unwrap());
    solver.advance_to(end - window).unwrap();
    let n = solver.len();
    let (mut p, mut y, mut rho) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let samples = 20;
    let mut growth: f64 = 0.0;
    for k in 1..=samples {
        solver
            .advance_to(end - window + window * f64::from(k) / f64::from(samples))
            .unwrap();
        let s = solver.snapshot().unwrap();
        growth = growth.max((energy(scene, &masses, &s) - e0) / e0.abs());
        for i in 0..n {
            p[i] += s.pressures[i] / f64::from(samples);
            y[i] += s.positions[i][1] / f64::from(samples);
            rho[i] += s.densities[i] / f64::from(samples);
        }
    }
    let exact = |y: f64| rho0 * g * (depth - y).max(0.0);
    let l2 = |keep: &dyn Fn(usize) -> bool| {
        let (num, den) = (0..n).filter(|&i| keep(i)).fold((0.0, 0.0), |(a, b), i| {
            let e = exact(y[i]);
            (a + (p[i] - e).powi(2), b + e * e)
        });
        (num / den).sqrt()
    };
    let deep = |i: usize| y[i] < depth - h;
    let dx = scene.fluid[0].spacing;
    let bottom: Vec<usize> = (0..n).filter(|&i| y[i] < dx).collect();
    let pb = bottom.iter().map(|&i| p[i]).sum::<f64>();
    let pe = bottom.iter().map(|&i| exact(y[i])).sum::<f64>();
    let density = (0..n)
        .filter(|&i| deep(i))
        .map(|i| {
            let hydrostatic = rho0 * (1.0 + exact(y[i]) / b).powf(1.0 / gamma);
            ((rho[i] - hydrostatic) / rho0).abs()
        })
        .fold(0.0, f64::max);
    Measured {
        l2_deep: l2(&deep),
        l2_all: l2(&|_| true),
        l2_2h: l2(&|i| y[i] < depth - 2.0 * h),
        bottom: (pb - pe) / pe,
        density,
        energy_growth: growth,
        outside: solver.stats().particles_outside,
    }
}

/// Bounds on one tank.
struct Bounds {
    l2: f64,
    bottom: f64,
    density: f64,
    energy: f64,
}

fn check(name: &str, m: &Measured, b: &Bounds) {
    eprintln!(
        "{name} (density map): L2 below h of the surface {:.4}, {m:?}",
        m.l2_deep
    );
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
    // growth 1.1e-3. Not yet the 2D's 2 % (see the module docs).
    let bounds = Bounds {
        l2: 0.07,
        bottom: 0.03,
        density: 0.01,
        energy: 3e-3,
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
