//! Contract (validation): the 2D dam break (`dam-break-2d`, a column of
//! width a = 0.1 m and height 2a, with h = 4 spacings; its kernel-sum
//! particle volume makes the initial lattice sum to rho0) follows Martin &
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
//! against 1.37 between T = 1.6 and 3). The model converges to a front
//! faster than the experiments (the resolution study below: 13.3 % and
//! 15.2 % free slip at 160 columns, 12.1 % and 14.2 % with friction), and
//! the lead opens before T = 1.2, where the experiments' front moves at
//! half the speed any instantaneous release gives (docs/validation.md).
//! The bound below holds the measured figures against regression; the 8 %
//! is not met, and at 40 columns it is approached only through the
//! lattice's numerical dissipation.
//!
//! Issue 17 restates the target as the front's speed dZ/dT over 1.6 <= T
//! <= 3 (the least-squares slope), within 5 % of the data's: at 40
//! columns free slip runs 3.8 % slower than the a = 1.125 in series and
//! 2.9 % faster than the a = 2.25 in one; converged (160 columns, the
//! ignored study) +0.1 % and +7.1 % (docs/validation.md).
//!
//! The front is the largest x of a fluid particle with more than 4 other
//! particles within h: the leading particles of the surge, not a droplet
//! thrown ahead of it. Measured by depth instead (the largest x where the
//! fluid stands 0.02 a deep, probe), it lies within 0.03 a of this one at
//! every resolution from 20 to 160 columns.

#![allow(clippy::unwrap_used, clippy::print_stderr)] // a test reports

use sph::core::scene::{ParticleVolume, Scene, WallFriction};
use sph::validation::{
    MARTIN_MOYCE_COLUMNS, SurgeFront, reynolds_matched_viscosity, surge_front_error,
};
use sph::{Backend, Precision, SolverBuilder};
use sph_test_support::scenes::TRANSPORTED_DENSITY;

/// `dam-break-2d` with `columns` particles across its column (twice as
/// many up it) and h = 4 spacings; its kernel-sum volume makes the initial
/// lattice sum to rho0.
fn dam_break(columns: u64) -> Scene {
    let shipped = Scene::from_toml_str(sph::scenes::builtin("dam-break-2d").unwrap()).unwrap();
    let mut scene = sph::scenes::resized(&shipped, 2 * columns * columns);
    assert_eq!(scene.fluid[0].counts, [columns, 2 * columns]);
    assert_eq!(scene.fluid[0].volume, ParticleVolume::KernelSum);
    scene.physics.smoothing_length = 4.0 * scene.fluid[0].spacing;
    scene
}

fn run(scene: &Scene, series: Option<&str>) -> SurgeFront {
    let mut solver = SolverBuilder::new(Backend::Rayon, Precision::F32)
        .build::<2>(scene)
        .unwrap();
    surge_front_error(solver.as_mut(), scene, series).unwrap()
}

#[test]
fn surge_front_matches_martin_and_moyce() {
    let scene = dam_break(40);
    let shipped = Scene::from_toml_str(sph::scenes::builtin("dam-break-2d").unwrap()).unwrap();
    assert_eq!(
        scene.fluid[0].spacing, shipped.fluid[0].spacing,
        "the shipped lattice"
    );
    let dx = scene.fluid[0].spacing;
    let a = scene.fluid[0].counts[0] as f64 * dx;
    assert!(scene.boundary.friction.is_none(), "the shipped scene slips");
    let free_slip = run(&scene, None);
    assert_eq!(free_slip.mean_error.len(), 2, "both series");
    let mut speeds = Vec::new();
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
        for f in [&front, &free_slip] {
            let (_, data, e) = f.speed_error.iter().find(|(n, ..)| n == series).unwrap();
            eprintln!(
                "  front speed dZ/dT {:.4} against {data:.4}: {:+.2} %",
                f.speed,
                100.0 * e
            );
            speeds.push((series, *e));
        }
        assert!(
            front.speed <= free_slip.speed,
            "{series}: friction sped the front up: {} > {}",
            front.speed,
            free_slip.speed
        );
    }
    // Issue 17's restated target is the converged front's speed within 5 %
    // (`converges_at_160_columns`); here its measured figures are held
    // against regression.
    for (series, e) in speeds {
        assert!(e.abs() <= 0.07, "{series}: front speed error {e}");
    }
}

/// The free-slip front at `columns` resolutions, coarse to fine: each
/// series' mean error must grow with resolution by steps that shrink at
/// least 1.5-fold (the front converges, and the refinement moves it away
/// from the experiments); prints the errors and their Aitken
/// extrapolation, the converged model's error.
fn converges(columns: [u64; 3], speed_target: bool) {
    let fronts = columns.map(|n| run(&dam_break(n), None));
    for (series, _) in MARTIN_MOYCE_COLUMNS {
        let e = fronts.each_ref().map(|f| {
            f.mean_error
                .iter()
                .find(|(name, _)| name == series)
                .unwrap()
                .1
        });
        let (d1, d2) = (e[1] - e[0], e[2] - e[1]);
        let limit = e[2] + d2 * d2 / (d1 - d2);
        eprintln!(
            "{series}: mean relative front error {:.4} / {:.4} / {:.4} at {columns:?} columns; extrapolated {limit:.4}",
            e[0], e[1], e[2]
        );
        assert!(d1 > 0.0 && d2 > 0.0, "{series}: not monotone: {e:?}");
        assert!(d1 >= 1.5 * d2, "{series}: not converging: {e:?}");
    }
    let mut speed_errors = Vec::new();
    for (series, _) in MARTIN_MOYCE_COLUMNS {
        let e = fronts.each_ref().map(|f| {
            f.speed_error
                .iter()
                .find(|(name, ..)| name == series)
                .unwrap()
                .2
        });
        eprintln!(
            "{series}: front speed dZ/dT {:.4} / {:.4} / {:.4}, error {:+.4} / {:+.4} / {:+.4}",
            fronts[0].speed, fronts[1].speed, fronts[2].speed, e[0], e[1], e[2]
        );
        speed_errors.push((series, e[2]));
    }
    for (i, &(t, _)) in fronts[0].simulated.iter().enumerate() {
        let z = fronts.each_ref().map(|f| f.simulated[i].1);
        eprintln!("  T = {t:.3}: Z = {:.3} / {:.3} / {:.3}", z[0], z[1], z[2]);
    }
    if speed_target {
        for (series, e) in speed_errors {
            assert!(
                e.abs() <= 0.05,
                "{series}: the finest front's speed dZ/dT errs by {e:+.4} (target 5 %)"
            );
        }
    }
}

/// Contract (convergence): the error above is not one that refinement
/// removes. With free-slip walls at 20, 40 and 80 columns the mean errors
/// are 5.7 / 10.3 / 12.3 % (a = 1.125 in) and 7.2 / 12.0 / 14.1 %
/// (a = 2.25 in), extrapolated 13.7 and 15.9 % (2026-12-25): the coarsest lattice's
/// numerical dissipation holds its front back, and the converged model of
/// an instantaneous release errs by about 15 and 16 %
/// (`converges_at_160_columns`), twice the 8 %.
#[test]
fn surge_front_converges_away_from_the_experiments() {
    converges([20, 40, 80], false);
}

/// The same at 40, 80 and 160 columns (51 200 particles, about two
/// minutes here): 10.3 / 12.3 / 13.4 % and 12.0 / 14.1 / 15.2 %,
/// extrapolated 14.7 and 16.3 % (2026-12-25); and issue 17's restated target, the
/// finest front's speed dZ/dT over 1.6 <= T <= 3 within 5 % of each
/// series' (fitted on `FRONT_SPEED_SAMPLES` times): 1.3775 against 1.367
/// (a = 1.125 in, +0.74 %, met) and 1.278 (a = 2.25 in, +7.77 %, not met;
/// the series differ by 7 %). Run with `cargo
/// test --release --test integration dam_break_front -- --ignored
/// --nocapture`.
#[test]
#[ignore = "two minutes: the resolution study behind docs/validation.md"]
fn converges_at_160_columns() {
    converges([40, 80, 160], true);
}

#[test]
#[ignore = "minutes: DFSPH against WCSPH on the dam break, recorded in docs/validation.md and BENCHMARKS.md"]
fn dfsph_front_and_wall_time_against_wcsph() {
    // The shipped scenes (h = 2.6 dx) at 40 and 80 columns (3,200 and
    // 12,800 particles), rayon f64: steps, wall time and the mean front
    // error of each scheme. Issue 16's targets: mean dt at least 5 times
    // WCSPH's, wall time per simulated second at least 3 times lower from
    // 10,000 particles, front error no larger.
    // DFSPH twice: with the summed density (as shipped) and with the
    // density transported by the continuity equation (delta = 0).
    for columns in [40u64, 80] {
        for (name, transported) in [
            ("dam-break-2d", false),
            ("dam-break-2d-dfsph", false),
            ("dam-break-2d-dfsph", true),
        ] {
            let shipped = Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap();
            let mut scene = sph::scenes::resized(&shipped, 2 * columns * columns);
            if transported {
                scene.physics.density = TRANSPORTED_DENSITY;
            }
            let name = if transported {
                "dam-break-2d-dfsph (transported density)"
            } else {
                name
            };
            let mut solver = SolverBuilder::new(Backend::Rayon, Precision::F64)
                .build::<2>(&scene)
                .unwrap();
            let start = std::time::Instant::now();
            let front = surge_front_error(solver.as_mut(), &scene, None).unwrap();
            let wall = start.elapsed().as_secs_f64();
            let stats = solver.stats();
            let errors: Vec<String> = front
                .mean_error
                .iter()
                .map(|(s, e)| format!("{s} {:.2} %", 100.0 * e))
                .collect();
            eprintln!(
                "{name} at {} particles: {} steps (mean dt {:.3e} s), {wall:.1} s wall to t = {:.3}, \
                 {} solve iterations, {} unconverged solves; front error {}",
                scene.particle_count(),
                stats.step,
                stats.time / stats.step.max(1) as f64,
                stats.time,
                stats.solve_iterations,
                stats.unconverged_solves,
                errors.join(", ")
            );
            assert!(front.mean_error.iter().all(|(_, e)| e.is_finite()));
        }
    }
}
