//! Contract: numerically hard scenes end well. Each runs on every backend
//! (serial f64, rayon f32, the GPU) and asserts, at every sampled state,
//! that every value is finite and no particle is outside the container
//! (f32: by more than a few units in the last place of the coordinates),
//! or that
//! the solver stops with its own `Unstable` error where one is due (never
//! a NaN in a snapshot): stiff Tait (gamma 7, c0 = 20 sqrt(g H)) with CFL steps;
//! coincident particles at the start (refused, naming the blocks); all
//! particles in one cell; the dam
//! break's impact on the far wall (at half the shipped resolution) with the density-map and the penalty
//! walls, and with wall friction (water, and 10^4 times as viscous); a
//! particle far from the others' bounding box; bowl-3d; the
//! continuity-density tanks and the dam break's impact with continuity
//! density; a fixed dt far too large with either density model. seed-3 is
//! in `seed_containers`, more of a fixed dt far too large in
//! `stability_guard`.

use super::backends::{self, Subject, builtin};
use sph::boundaries::Walls;
use sph::core::eos::EosSpec;
use sph::core::geometry::Sdf;
use sph::core::scene::{BoundaryModel, DensitySpec, FluidBlock, Scene, TimeStep, WallFriction};
use sph::core::{Snapshot, SolverError};

/// Every value finite and every particle inside the container, to within
/// the precision's rounding of positions ([`Subject::position_tolerance`]).
pub(super) fn sound<const D: usize>(scene: &Scene, s: &Snapshot<D>, subject: &Subject, what: &str) {
    let walls = Walls::<f64, D>::from_scene(scene).unwrap();
    for i in 0..s.len() {
        let finite = s.positions[i]
            .iter()
            .chain(s.velocities[i].iter())
            .all(|c| c.is_finite())
            && s.densities[i].is_finite()
            && s.pressures[i].is_finite();
        assert!(
            finite,
            "{what}: particle {i} is not finite at t = {}",
            s.time
        );
        assert!(
            walls.sdf.distance(&s.positions[i])
                >= -subject.position_tolerance(s.positions[i].as_slice()),
            "{what}: particle {i} left the container at t = {}: {:?}",
            s.time,
            s.positions[i].as_slice()
        );
    }
}

/// dam-break-2d at half its resolution (20 x 40 particles; spacing, h and
/// the penalty's particle radius doubled): the same collapse and impact on
/// the far wall with a quarter of the particles and half the steps, so that
/// the impacts below run on every backend in CI time. The shipped
/// resolution runs its whole duration in `builtin_scenes_run` and its surge
/// front against the experiment in `dam_break_front`.
fn coarse_dam_break() -> Scene {
    at_half_resolution("dam-break-2d")
}

/// The built-in scene `name` (one fluid block from its corner, half a
/// spacing from the walls) at half its resolution: spacing and h doubled,
/// half the particles along each axis.
pub(super) fn at_half_resolution(name: &str) -> Scene {
    let mut s = builtin(name);
    let block = &mut s.fluid[0];
    block.spacing *= 2.0;
    block.counts = block.counts.iter().map(|&c| c / 2).collect();
    block.origin = vec![0.5 * block.spacing; block.counts.len()];
    s.physics.smoothing_length *= 2.0;
    s
}

/// Runs `scene` to `until` in `samples` stages on every backend, checking
/// each stage; prints each backend's steps (and pressure solves).
pub(super) fn runs_soundly<const D: usize>(scene: &Scene, until: f64, samples: u32, what: &str) {
    for subject in backends::all() {
        let start = std::time::Instant::now();
        let mut s = subject.builder.build::<D>(scene).unwrap();
        let label = format!("{what} ({})", subject.label);
        sound(scene, &s.snapshot().unwrap(), &subject, &label);
        for k in 1..=samples {
            s.advance_to(until * f64::from(k) / f64::from(samples))
                .unwrap_or_else(|e| panic!("{label}: {e}"));
            sound(scene, &s.snapshot().unwrap(), &subject, &label);
        }
        eprintln!(
            "{label}: {} steps to t = {until}, {} solve iterations, {} unconverged solves \
             ({:.1} s)",
            s.stats().step,
            s.stats().solve_iterations,
            s.stats().unconverged_solves,
            start.elapsed().as_secs_f64()
        );
    }
}

#[test]
fn stiff_tait_with_cfl_steps() {
    // dam-break-2d with c0 = 20 sqrt(g H), H = 2a = 0.2 m: 28 m/s.
    let mut scene = builtin("dam-break-2d");
    scene.physics.eos = Some(EosSpec::Tait {
        sound_speed: 20.0 * (9.81f64 * 0.2).sqrt(),
        gamma: 7.0,
        clamp_negative: true,
    });
    runs_soundly::<2>(&scene, 0.05, 5, "stiff Tait");
}

#[test]
fn coincident_particles_at_the_start_are_refused_naming_the_blocks() {
    // Two identical blocks: every particle would have a twin at distance 0
    // and stay stacked on it for ever. Every backend refuses the scene
    // (issue 15), naming both blocks.
    let mut scene = builtin("dam-break-2d");
    scene.fluid[0].counts = vec![10, 10];
    scene.fluid.push(scene.fluid[0].clone());
    for subject in backends::all() {
        match subject.builder.build::<2>(&scene) {
            Err(SolverError::InvalidScene(p)) => {
                let m = p.to_string();
                assert!(
                    m.contains("fluid[1]") && m.contains("overlaps fluid[0]"),
                    "{m}"
                );
            }
            Err(e) => panic!("{}: another error: {e}", subject.label),
            Ok(_) => panic!("{}: coincident particles were accepted", subject.label),
        }
    }
}

#[test]
fn all_particles_in_one_cell() {
    // 20 x 20 particles h / 40 apart in seed-1's circle.
    let mut scene = builtin("seed-1");
    scene.fluid[0].counts = vec![20, 20];
    scene.fluid[0].spacing = 0.02;
    scene.fluid[0].origin = vec![1.4, 1.4];
    scene.time.step = TimeStep::Fixed { dt: 1e-3 };
    runs_soundly::<2>(&scene, 0.2, 4, "one cell");
}

#[test]
fn dam_break_impact_on_the_far_wall_with_both_wall_models() {
    // The surge reaches the far wall (x = 8 a) at T ~ 5.5, t ~ 0.39 s.
    let density_map = coarse_dam_break();
    runs_soundly::<2>(&density_map, 0.5, 5, "impact, density map");
    let mut penalty = density_map.clone();
    penalty.boundary.model = BoundaryModel::Penalty {
        stiffness: 1.0e5,
        particle_radius: 0.5 * density_map.fluid[0].spacing,
    };
    runs_soundly::<2>(&penalty, 0.5, 5, "impact, penalty");
}

#[test]
fn dam_break_with_wall_friction_from_water_to_syrup() {
    // Spalding's wall friction for water through the impact on the far
    // wall, and at 10^4 times water's viscosity (the law's viscous
    // sublayer, a drag as fast as the viscous CFL limit allows) through
    // the collapse.
    let mut water = coarse_dam_break();
    water.boundary.friction = Some(WallFriction::Spalding {
        kinematic_viscosity: 1e-6,
    });
    runs_soundly::<2>(&water, 0.5, 5, "impact, wall friction (water)");
    let mut syrup = water.clone();
    syrup.boundary.friction = Some(WallFriction::Spalding {
        kinematic_viscosity: 1e-2,
    });
    runs_soundly::<2>(&syrup, 0.1, 2, "collapse, wall friction (nu = 1e-2)");
}

#[test]
fn a_particle_far_from_the_others() {
    // One particle 1e4 h away in a tank that holds both: the hash grid has
    // no bounds to overflow.
    let mut scene = builtin("dam-break-2d");
    scene.fluid[0].counts = vec![10, 10];
    scene.boundary.geometry = sph::core::geometry::SdfSpec::InsideBox {
        center: vec![50.0, 50.0],
        half_extents: vec![50.0, 50.0],
    };
    scene.fluid.push(FluidBlock {
        origin: vec![65.0, 70.0],
        counts: vec![1, 1],
        ..scene.fluid[0].clone()
    });
    runs_soundly::<2>(&scene, 0.05, 5, "far particle");
}

#[test]
fn bowl_3d_runs_soundly() {
    runs_soundly::<3>(&builtin("bowl-3d"), 0.05, 5, "bowl-3d");
}

#[test]
fn continuity_density_tanks_with_cfl_steps() {
    // The shipped tanks (continuity density, dynamic relaxation) through
    // the start of their settling (its first, largest density transient:
    // 0.15 s is about 200 steps of the 2D tank, 50 of the 3D one) and the
    // impact of the dam break's surge with it. Their whole runs are in
    // `builtin_scenes_run` (rayon) and `hydrostatic_tank` (f64).
    runs_soundly::<2>(&builtin("hydrostatic-2d"), 0.15, 3, "hydrostatic-2d");
    runs_soundly::<3>(&builtin("hydrostatic-3d"), 0.05, 2, "hydrostatic-3d");
    let mut dam = coarse_dam_break();
    dam.physics.density = DensitySpec::Continuity {
        delta: 0.1,
        dissipative: false,
    };
    runs_soundly::<2>(&dam, 0.5, 5, "impact, continuity density");
}

#[test]
fn a_blow_up_is_the_solvers_error_not_a_nan() {
    // dam-break-2d at a fixed dt 50 times its CFL step, with summed and
    // with continuity density (whose density can go negative: the
    // solver's error too).
    let mut summed = builtin("dam-break-2d");
    summed.time.step = TimeStep::Fixed { dt: 6e-3 };
    let mut continuity = summed.clone();
    continuity.physics.density = DensitySpec::Continuity {
        delta: 0.1,
        dissipative: false,
    };
    for subject in backends::every_precision() {
        for scene in [&summed, &continuity] {
            let mut s = subject.builder.build::<2>(scene).unwrap();
            let err = s.steps(100, None).unwrap_err();
            assert!(
                matches!(err, SolverError::Unstable { .. }),
                "{}: {err}",
                subject.label
            );
            let snap = s.snapshot().unwrap();
            assert!(
                snap.positions
                    .iter()
                    .chain(&snap.velocities)
                    .all(|x| x.iter().all(|c| c.is_finite()))
            );
        }
    }
}
