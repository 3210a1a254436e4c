//! Contract (validation): water at rest in a tank with density-map walls
//! has the hydrostatic pressure once settled (`hydrostatic-2d`,
//! `hydrostatic-3d` as shipped, continuity density, f64): relative L2
//! error of the time-averaged pressure <= 2 % over the whole column, the
//! bottom layer's pressure within 2 %, density within 1 % of the
//! hydrostatic density below h of the surface, no particle outside the
//! tank, and the total energy of the undamped, settled tank does not grow:
//! the mean of the last quarter of 30 samples over 0.5 s against the first
//! quarter's, no more than 5e-6 of the energy up. The diffusion without
//! its limiter pumped 1.5e-5 to 5e-5 in; what is left (+1.7e-6) is not the
//! diffusion's, which is dissipative by construction
//! (sph-cpu/tests/continuity_density.rs). It is the walls' pressure term
//! (the solid as rest-density fluid at the particle's own pressure, not
//! exactly conservative), and within it the scale of the buoyancy along
//! the walls near the free surface: without the scale the growth is
//! +2.8e-7, but the wall's top particles climb it (docs/validation.md).
//!
//! The exact pressure is that of the simulated, weakly compressible water
//! (`sph::validation::hydrostatic_pressure`: dp/dy = -rho(p) |g| under the
//! column's weight); the incompressible `rho0 |g| (H - y)`, H the depth the
//! mass fills at rest density, is up to 1 % above it at depth and is
//! reported beside it (`l2_incompressible`, below 2 h of the surface).
//! Pressures are averaged per particle over the last 0.25 s (every step,
//! weighted by its dt).
//!
//! Measured (docs/validation.md): 2D (layered walls, dissipative diffusion)
//! L2 0.37 %, bottom -1.1 %, energy +1.7e-6; 3D (continuum walls) 1.7 %,
//! bottom -1.2 %, energy -2.0e-3. With the hydrostatic correction alone the
//! 2D diffusion pumped energy in at 0.04 J/s (+5e-5 over the 0.5 s with the
//! continuum walls, +1.5e-5 with the layered ones), which the dissipative
//! diffusion rules out.
//! Probes in the settled 2D tank read the exact pressure within 1 % of
//! the floor's, on the floor and a side wall as in the water (measured
//! -0.68 % on the floor, within 0.1 % elsewhere), and the gauges the
//! compressed column's surface within a tenth of a spacing (measured
//! 3e-5 m).
//! The penalty walls are measured on the same case and reported: they need
//! not pass.

#![allow(clippy::unwrap_used, clippy::print_stderr)] // a test reports

use sph::core::Solver;
use sph::core::probes::ProbeReading;
use sph::core::scene::{
    BoundaryModel, DensitySpec, LinearSolver, PressureSolver, ProbeSpec, Scene,
};
use sph::validation::{Hydrostatic, hydrostatic_error, hydrostatic_pressure};
use sph::{Backend, Precision, SolverBuilder};
use sph_test_support::scenes::TRANSPORTED_DENSITY;

fn builtin(name: &str) -> Scene {
    Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap()
}

fn measure<const D: usize>(scene: &Scene) -> Hydrostatic {
    measured::<D>(scene).0
}

/// The measurement and the settled solver.
fn measured<const D: usize>(scene: &Scene) -> (Hydrostatic, Box<dyn Solver<D>>) {
    // Rayon is bitwise equal to serial (tests/parallel_path_parity.rs).
    let mut solver = SolverBuilder::new(Backend::Rayon, Precision::F64)
        .build::<D>(scene)
        .unwrap();
    let m = hydrostatic_error(solver.as_mut(), scene, 0.25).unwrap();
    (m, solver)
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
    assert!(m.l2_all <= b.l2, "{name}: L2 pressure error {}", m.l2_all);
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

/// The targets, for both tanks.
const TARGETS: Bounds = Bounds {
    l2: 0.02,
    bottom: 0.02,
    density: 0.01,
    energy: 5e-6,
};

#[test]
fn hydrostatic_2d_matches_the_exact_pressure() {
    let mut scene = builtin("hydrostatic-2d");
    // Probes read the settled tank (tests/probes.rs holds them to their
    // definition): sensors on the floor, on a side wall, in the water and
    // near the surface, and gauges away from the walls.
    let sensors = [[0.5, 0.0], [0.0, 0.1], [0.5, 0.25], [0.3, 0.45]];
    for (k, x) in sensors.iter().enumerate() {
        scene.probes.push(ProbeSpec::Pressure {
            name: format!("p{k}"),
            position: x.to_vec(),
        });
    }
    for (k, x) in [0.5, 0.1].iter().enumerate() {
        scene.probes.push(ProbeSpec::Height {
            name: format!("h{k}"),
            position: vec![*x, 0.0],
            length: 0.75,
        });
    }
    let (m, mut solver) = measured::<2>(&scene);
    check("hydrostatic-2d", &m, &TARGETS);
    // The exact pressure of the weakly compressible column under the
    // weight of depth H = 0.5 m at rest density, and its surface, where
    // that pressure falls to zero (1.2 spacings below H, compressed).
    let (weight, dx) = (1000.0 * 9.81 * 0.5, 0.01);
    let exact = |y: f64| hydrostatic_pressure(&scene, weight, y);
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if exact(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    let surface = lo;
    let readings = solver.probe().unwrap();
    eprintln!("hydrostatic-2d probes (surface {surface:.5} m): {readings:?}");
    for (k, r) in readings.iter().enumerate() {
        match *r {
            ProbeReading::Pressure { pressure, .. } => {
                let want = exact(sensors[k][1]);
                assert!(
                    (pressure - want).abs() <= 0.01 * weight,
                    "sensor {k} at {:?}: {pressure:.1} Pa, hydrostatic {want:.1} Pa",
                    sensors[k]
                );
            }
            ProbeReading::Height { height } => assert!(
                (height - surface).abs() <= 0.1 * dx,
                "gauge {k}: {height} m, the surface at {surface} m"
            ),
        }
    }
}

#[test]
fn hydrostatic_3d_matches_the_exact_pressure() {
    check(
        "hydrostatic-3d",
        &measure::<3>(&builtin("hydrostatic-3d")),
        &TARGETS,
    );
}

#[test]
#[ignore = "a study: the summed density on the 2D tank, recorded in docs/validation.md"]
fn summed_density_on_the_2d_tank_is_measured() {
    // The summation density on the same tank, recorded in
    // docs/validation.md: within 2 h of the free surface it lacks the
    // neighbours above and the top layers pair up.
    let mut scene = builtin("hydrostatic-2d");
    scene.physics.density = DensitySpec::Summation;
    let m = measure::<2>(&scene);
    eprintln!("hydrostatic-2d (summed density): {m:?}");
    assert_eq!(m.outside, 0);
    assert!(m.l2_all.is_finite() && m.bottom.is_finite());
}

#[test]
#[ignore = "a study: the penalty walls on the 2D tank, recorded in docs/validation.md"]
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

#[test]
#[ignore = "minutes: DFSPH on the 2D tank with each linear solver, recorded in docs/validation.md"]
fn dfsph_on_the_2d_tank_is_measured() {
    // hydrostatic-2d-dfsph as shipped: the density transported by the
    // pressure system's own divergence (continuity, delta = 0), where the
    // free surface keeps rho0. Issue 16's L2 target (1 %) and the WCSPH
    // tanks' energy bound hold on Jacobi (measured L2 0.61 %, bottom
    // +0.31 %, energy -6.3e-5); the Krylov solvers are recorded and held
    // to staying in the tank.
    for solver in [
        LinearSolver::Jacobi,
        LinearSolver::Bicgstab,
        LinearSolver::ConjugateGradient,
    ] {
        let mut scene = builtin("hydrostatic-2d-dfsph");
        if let PressureSolver::Dfsph { linear_solver, .. } = &mut scene.physics.pressure {
            *linear_solver = solver;
        }
        let start = std::time::Instant::now();
        let m = measure::<2>(&scene);
        eprintln!(
            "hydrostatic-2d-dfsph ({}): {m:?} in {:.1} s",
            solver.name(),
            start.elapsed().as_secs_f64()
        );
        assert_eq!(m.outside, 0, "{}: particles left the tank", solver.name());
        if solver == LinearSolver::Jacobi {
            assert!(m.l2_all <= 0.01, "jacobi: L2 {:.2} %", 100.0 * m.l2_all);
            assert!(
                m.bottom.abs() <= TARGETS.bottom,
                "jacobi: bottom {:.2} %",
                100.0 * m.bottom
            );
            assert!(
                m.energy_growth <= TARGETS.energy,
                "jacobi: energy grew by {}",
                m.energy_growth
            );
        }
    }
}

#[test]
#[ignore = "minutes on lavapipe: DFSPH on the 2D tank on the GPU, recorded in docs/validation.md"]
fn dfsph_on_the_2d_tank_on_the_gpu_is_measured() {
    // The shipped tank (transported density, Jacobi) on the device, f32:
    // held to the same targets as the CPU's f64 run above.
    let scene = builtin("hydrostatic-2d-dfsph");
    let built = SolverBuilder::new(Backend::Gpu, Precision::F32).build::<2>(&scene);
    let Some(mut solver) = sph_test_support::gpu::or_skip(built, "the GPU tank") else {
        return;
    };
    let start = std::time::Instant::now();
    let m = hydrostatic_error(solver.as_mut(), &scene, 0.25).unwrap();
    eprintln!(
        "hydrostatic-2d-dfsph (gpu, f32): {m:?} in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    assert_eq!(m.outside, 0, "particles left the tank");
    assert!(m.l2_all <= 0.01, "L2 {:.2} %", 100.0 * m.l2_all);
    assert!(
        m.bottom.abs() <= TARGETS.bottom,
        "bottom {:.2} %",
        100.0 * m.bottom
    );
}

#[test]
#[ignore = "minutes: DFSPH with the summed density on the 2D tank, recorded in docs/validation.md"]
fn dfsph_with_the_summed_density_on_the_2d_tank_is_measured() {
    // The summed density's deficiency within a support of the free
    // surface keeps the summed DFSPH tank at 3 % (its top layers
    // alternate): recorded, held to staying in the tank and to the energy
    // bound (measured L2 3.0 %, energy +1.9e-6).
    let mut scene = builtin("hydrostatic-2d-dfsph");
    scene.physics.density = DensitySpec::Summation;
    let start = std::time::Instant::now();
    let m = measure::<2>(&scene);
    eprintln!(
        "hydrostatic-2d-dfsph (summed density): {m:?} in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    assert_eq!(m.outside, 0, "particles left the tank");
    assert!(
        m.energy_growth <= TARGETS.energy,
        "energy grew by {}",
        m.energy_growth
    );
}

#[test]
#[ignore = "minutes: DFSPH on the 3D tank, two walls and two densities, recorded in docs/validation.md"]
fn dfsph_on_the_3d_tank_is_measured() {
    // hydrostatic-3d (20 x 12 x 20 particles, h = 3.5 dx) with
    // hydrostatic-2d-dfsph's DFSPH settings: no equation of state, Mueller
    // viscosity mu = 1, the lattice's kernel-sum volume, CFL steps bound by
    // the flow; the shipped continuum walls and the 2D DFSPH tank's
    // layered ones, each with the summed and the transported density.
    // Issue 16's 3D target (L2 <= 2 %) is not met: this records where it
    // stands (docs/validation.md).
    let dfsph = builtin("hydrostatic-2d-dfsph");
    for layered in [false, true] {
        for transported in [false, true] {
            let mut scene = builtin("hydrostatic-3d");
            scene.name = "hydrostatic-3d-dfsph".into();
            scene.physics.eos = None;
            scene.physics.pressure_form = None;
            scene.physics.pressure = dfsph.physics.pressure;
            scene.physics.viscosity = dfsph.physics.viscosity;
            scene.fluid[0].volume = dfsph.fluid[0].volume;
            scene.time.step = dfsph.time.step;
            if layered {
                scene.boundary.model = dfsph.boundary.model;
            }
            if transported {
                scene.physics.density = TRANSPORTED_DENSITY;
            } else {
                scene.physics.density = DensitySpec::Summation;
            }
            let start = std::time::Instant::now();
            let m = measure::<3>(&scene);
            eprintln!(
                "hydrostatic-3d-dfsph ({} walls, {} density): {m:?} in {:.1} s",
                if layered { "layered" } else { "continuum" },
                if transported { "transported" } else { "summed" },
                start.elapsed().as_secs_f64()
            );
            assert_eq!(m.outside, 0, "particles left the tank");
            assert!(m.l2_all.is_finite() && m.bottom.is_finite());
        }
    }
}
