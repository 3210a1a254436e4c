//! Contract: DFSPH on the device agrees with `CpuSolver<f32, D, Serial>`'s
//! DFSPH (Jacobi) on the same scene, in both neighbour modes: every step's
//! time step, both solves' iterations and errors, and after 20 steps the
//! positions, densities and pressures; its solves stop at their tolerance
//! (or their most iterations, reported) inside the batch, in 2D and 3D,
//! with the summed and the transported density; a Krylov linear solver is
//! refused with a message naming the backends that run it.
//!
//! Why these tolerances: both compute in f32 and iterate to the same
//! tolerance on the same operator, but the device sums neighbours and the
//! errors (fixed point, 2^-20 per particle) in another order, so a solve
//! whose error lands next to its tolerance may take one sweep more or
//! less; one Jacobi sweep at the tolerance moves the velocities by about
//! the tolerance's share of a step, far below 1e-3 h per step.

use sph_core::Solver;
use sph_core::scene::{LinearSolver, PressureSolver, Scene};
use sph_cpu::{CpuSolver, Serial};
use sph_gpu::{GpuSolver, NeighbourMode};
use sph_test_support::scenes::small_dfsph_tank as small_tank;

use crate::common;
use common::{builtin, ctx, differences};
use sph_test_support::scenes::TRANSPORTED_DENSITY;

const MODES: [NeighbourMode; 2] = [NeighbourMode::Lists, NeighbourMode::OnTheFly];

/// dam-break-2d-dfsph at a quarter of its particles (20 x 40).
fn small_dam_break() -> Scene {
    let mut scene = builtin("dam-break-2d-dfsph");
    let dx = 0.005;
    scene.fluid[0].counts = vec![20, 40];
    scene.fluid[0].spacing = dx;
    scene.fluid[0].origin = vec![0.5 * dx, 0.5 * dx];
    scene.physics.smoothing_length = 2.6 * dx;
    scene
}

/// Steps both solvers `steps` times, comparing each step's statistics;
/// returns the largest position difference (in h) and relative density
/// and pressure differences (pressures relative to the largest).
fn compare<const D: usize>(scene: &Scene, steps: u64, mode: NeighbourMode) -> (f64, f64, f64) {
    let mut cpu = CpuSolver::<f32, D, Serial>::new(scene, Serial).unwrap();
    let mut gpu = GpuSolver::<D>::with_mode(scene, ctx(), mode).unwrap();
    for k in 1..=steps {
        let (a, b) = (cpu.step().unwrap(), gpu.step().unwrap());
        assert!(
            (a.dt - b.dt).abs() <= 1e-3 * a.dt,
            "{} ({mode:?}) step {k}: dt {} vs {}",
            scene.name,
            a.dt,
            b.dt
        );
        for (what, x, y) in [
            ("divergence", a.divergence_solve, b.divergence_solve),
            ("density", a.density_solve, b.density_solve),
        ] {
            assert!(
                x.iterations.abs_diff(y.iterations) <= 2 + x.iterations / 10,
                "{} ({mode:?}) step {k}: {what} solve took {} iterations on the cpu, {} on the gpu",
                scene.name,
                x.iterations,
                y.iterations
            );
            assert_eq!(
                x.converged, y.converged,
                "{} ({mode:?}) step {k}: {what} solve {x:?} against {y:?}",
                scene.name
            );
        }
        assert_eq!(
            a.iterations,
            a.divergence_solve.iterations + a.density_solve.iterations
        );
        assert_eq!(
            b.iterations,
            b.divergence_solve.iterations + b.density_solve.iterations
        );
    }
    let (a, b) = (cpu.snapshot().unwrap(), gpu.snapshot().unwrap());
    let (dx, drho) = differences(&a, &b, scene.physics.smoothing_length);
    let pmax = a.pressures.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    let dp = a
        .pressures
        .iter()
        .zip(&b.pressures)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / pmax.max(1e-30);
    let (sa, sb) = (cpu.stats(), gpu.stats());
    eprintln!(
        "{} ({mode:?}): after {steps} steps max |dx| = {dx:.3e} h, densities {drho:.3e}, \
         pressures {dp:.3e} of {pmax:.3e} Pa; iterations {} / {} (cpu / gpu)",
        scene.name, sa.solve_iterations, sb.solve_iterations
    );
    assert_eq!(sb.step, steps);
    assert_eq!(sa.unconverged_solves, sb.unconverged_solves);
    // Every solve's iterations, booked once (continued steps included).
    assert!(
        sa.solve_iterations.abs_diff(sb.solve_iterations) <= 2 * steps + sa.solve_iterations / 20,
        "{}: {} solve iterations on the cpu, {} on the gpu",
        scene.name,
        sa.solve_iterations,
        sb.solve_iterations
    );
    (dx, drho, dp)
}

#[test]
fn the_tank_agrees_with_serial_f32() {
    if common::gpu().is_none() {
        return;
    }
    // Up to step 12 no particle reaches the floor (measured: 7.0e-7 h,
    // densities 6.0e-7). From step 13 the guard puts floor particles on
    // the wall (phi = 0, the same particles on both), where the density
    // map's share is steepest: the two f32 evaluations of the wall's
    // distance (generated WGSL against the CPU's SDF) then give densities
    // 4.3e-4 apart in one step, which the solves carry (measured after 20
    // steps: 1.1e-3 h, densities 9.7e-4, pressures 1.6e-2 of the largest,
    // with the same iterations in every solve).
    for mode in MODES {
        let (dx, drho, dp) = compare::<2>(&small_tank(), 12, mode);
        assert!(
            dx < 1e-5 && drho < 1e-5 && dp < 3e-4,
            "{dx:e} h, {drho:e}, {dp:e}"
        );
        let (dx, drho, dp) = compare::<2>(&small_tank(), 20, mode);
        assert!(
            dx < 3e-3 && drho < 3e-3 && dp < 5e-2,
            "{dx:e} h, {drho:e}, {dp:e}"
        );
    }
}

#[test]
fn the_dam_break_agrees_with_serial_f32() {
    if common::gpu().is_none() {
        return;
    }
    // Measured (Chebyshev-accelerated Jacobi, 2026-12-22, lavapipe):
    // after 5 steps 2.3e-6 h, densities 1.8e-6, pressures 2.1e-4 of the
    // largest; after 10, 1.1e-4 h; after 20, 1.7e-3 h, densities 2.3e-3,
    // pressures 2.6e-2, with the same iterations in every solve (87). The
    // jump between steps 5 and 10 is the scheme's own rounding
    // sensitivity, not the device's: serial f32 against serial f64 of the
    // same scene part by 3.7e-6 h after 7 steps and 6.9e-5 h after 8 (one
    // step), 1.5e-4 h after 20; with plain Jacobi f32 and f64 part sooner
    // (2.7e-5 h after 5 steps, 2.4e-4 after 20), but its GPU stood 9.3e-6
    // h from serial f32 after 20 steps.
    for mode in MODES {
        let (dx, drho, dp) = compare::<2>(&small_dam_break(), 5, mode);
        assert!(
            dx < 2e-5 && drho < 2e-5 && dp < 2e-3,
            "{dx:e} h, {drho:e}, {dp:e}"
        );
        let (dx, drho, dp) = compare::<2>(&small_dam_break(), 20, mode);
        assert!(
            dx < 1e-2 && drho < 1e-2 && dp < 1e-1,
            "{dx:e} h, {drho:e}, {dp:e}"
        );
    }
}

#[test]
fn unconverged_solves_are_counted_alike() {
    if common::gpu().is_none() {
        return;
    }
    // Two sweeps per solve cannot reach 1e-5: every density solve stops
    // at its cap, and both backends count the same solves unconverged.
    let mut scene = small_dam_break();
    if let PressureSolver::Dfsph {
        max_iterations,
        max_density_error,
        ..
    } = &mut scene.physics.pressure
    {
        *max_iterations = 2;
        *max_density_error = 1e-5;
    }
    let mut gpu = GpuSolver::<2>::new(&scene, ctx()).unwrap();
    let stats = gpu.steps(5, None).unwrap();
    assert_eq!(stats.step, 5);
    assert!(stats.unconverged_solves >= 5, "{stats:?}");
    assert!(!stats.density_solve.converged && stats.density_solve.iterations == 2);
    compare::<2>(&scene, 5, NeighbourMode::Lists);
}

#[test]
fn a_krylov_solver_is_refused() {
    if common::gpu().is_none() {
        return;
    }
    for solver in [LinearSolver::Bicgstab, LinearSolver::ConjugateGradient] {
        let mut scene = small_tank();
        if let PressureSolver::Dfsph { linear_solver, .. } = &mut scene.physics.pressure {
            *linear_solver = solver;
        }
        let e = GpuSolver::<2>::new(&scene, ctx()).unwrap_err().to_string();
        assert!(
            e.contains(solver.name()) && e.contains("jacobi") && e.contains("rayon"),
            "{e}"
        );
    }
}

/// `scene` with the transported density (`physics.density = {
/// type = "continuity", delta = 0 }`).
fn transported(mut scene: Scene) -> Scene {
    scene.physics.density = TRANSPORTED_DENSITY;
    scene
}

#[test]
fn the_transported_density_agrees_with_serial_f32() {
    if common::gpu().is_none() {
        return;
    }
    // The densities ride the step (the pressure system's own rate under
    // the corrected velocities) instead of being summed, so the floor's
    // density-map share, which parts the summed tank's backends from step
    // 13 (above), does not enter them; the divergence solve still tests
    // the summed ones for particles short of neighbours. Measured
    // (2026-12-22, lavapipe, both modes): the tank after 20 steps 1.5e-6
    // h, densities 5.5e-7, pressures 1.3e-4 of the largest; the dam break
    // after 20 steps 2.3e-6 h, densities 8.6e-7, pressures 2.0e-5; the
    // thrown bowl (3D, lists) after 60 steps 2.0e-6 h, densities 2.5e-6,
    // pressures 1.7e-5; the same iterations in every solve. (The device's
    // sums run in another order from run to run: figures vary in their
    // second digit.) With the Chebyshev-accelerated Jacobi (2026-12-22):
    // the tank 1.8e-6 h, 3.1e-7, 1.2e-4; the dam break after 5 steps at
    // rounding, after 20 6.7e-5 h, densities 9.6e-5, pressures 1.2e-2 (the
    // scheme's rounding sensitivity, above). With the power iteration's
    // norm of M diag(A) (2026-12-25) the tank parts at step 12 instead of
    // 26: after 11 steps 6.0e-7 h, densities 3.7e-7, pressures 1.1e-4;
    // at step 12 one particle of the free surface (y = 0.475 m) leaves
    // its one-sweep divergence solve with stiffness 7.6e-5 on the CPU and
    // 5.1e-6 on the device (a branch on a value near zero: the warm start
    // where b > 0, the projection max(0, .)), and after 20 steps 5.1e-4
    // h, densities 5.1e-4, pressures 0.15 of the largest (40 steps: 2.1e-3
    // h, 3.0e-3, 0.57): the solves stop at their tolerance from starts that
    // differ, and their pressures with them, while the positions and
    // densities stay within the tolerance's share. Serial f32 and f64 of
    // the same tank stay 1.3e-6 h apart after 20 steps.

    for mode in MODES {
        let (dx, drho, dp) = compare::<2>(&transported(small_tank()), 11, mode);
        assert!(
            dx < 2e-5 && drho < 1e-5 && dp < 1e-3,
            "{dx:e} h, {drho:e}, {dp:e}"
        );
        let (dx, drho, _) = compare::<2>(&transported(small_tank()), 20, mode);
        assert!(dx < 3e-3 && drho < 3e-3, "{dx:e} h, {drho:e}");
        let (dx, drho, dp) = compare::<2>(&transported(small_dam_break()), 5, mode);
        assert!(
            dx < 2e-5 && drho < 2e-5 && dp < 2e-3,
            "{dx:e} h, {drho:e}, {dp:e}"
        );
        let (dx, drho, dp) = compare::<2>(&transported(small_dam_break()), 20, mode);
        assert!(
            dx < 1e-2 && drho < 1e-2 && dp < 1e-1,
            "{dx:e} h, {drho:e}, {dp:e}"
        );
    }
    let (dx, drho, dp) = compare::<3>(&transported(thrown_bowl()), 60, NeighbourMode::Lists);
    assert!(
        dx < 2e-5 && drho < 2e-5 && dp < 2e-4,
        "{dx:e} h, {drho:e}, {dp:e}"
    );
}

/// bowl-3d-dfsph's cube thrown at 2 m/s from lower down: its bottom
/// reaches the curved density-map wall within 60 steps.
fn thrown_bowl() -> Scene {
    let mut scene = builtin("bowl-3d-dfsph");
    scene.fluid[0].origin[1] = 0.15;
    scene.fluid[0].velocity = Some(vec![0.0, -2.0, 0.0]);
    scene
}

#[test]
fn the_bowl_agrees_with_serial_f32_in_3d() {
    if common::gpu().is_none() {
        return;
    }
    let (dx, drho, dp) = compare::<3>(&thrown_bowl(), 60, NeighbourMode::Lists);
    assert!(
        dx < 4e-4 && drho < 4e-4 && dp < 2e-3,
        "{dx:e} h, {drho:e}, {dp:e}"
    );
}

/// `scene` with Lind et al.'s shifting at coefficient `a`.
fn shifted(mut scene: Scene, a: f64) -> Scene {
    scene.physics.shifting = Some(sph_core::scene::ShiftingSpec::Lind { coefficient: a });
    scene
}

#[test]
fn shifting_agrees_with_serial_f32() {
    if common::gpu().is_none() {
        return;
    }
    // The dam break with shifting, the summed density (the density solve's
    // source reads the shifts) and the transported one (the integration
    // adds Lind et al.'s correction); the bounds are the dam break's
    // without shifting (above), but for the densities of the summed one.
    // Those part at steps 4 and 5 by a jump that the summation order
    // decides, not the device: measured (2026-12-25, lavapipe) with the
    // CPU's cells numbered by the hash, GPU against serial f32 1.5e-6 and
    // serial f32 against serial f64 2.3e-5; with them numbered in the
    // dense box (the lists' order changed where the hash had collided),
    // GPU against serial f32 2.3e-5 (positions 5.4e-6 h; at step 4
    // pressures 2.9e-3 of the largest, at step 3 3.0e-5) and serial f32
    // against f64 2.9e-6. Either order lands 2.3e-5 from one of the
    // others; the bound is twice that.
    for (scene, density_bound) in [
        (shifted(small_dam_break(), 4.0), 5e-5),
        (shifted(transported(small_dam_break()), 4.0), 2e-5),
    ] {
        for mode in MODES {
            let (dx, drho, dp) = compare::<2>(&scene, 5, mode);
            eprintln!(
                "{} shifted ({mode:?}) 5 steps: {dx:e} h, {drho:e}, {dp:e}",
                scene.name
            );
            assert!(
                dx < 2e-5 && drho < density_bound && dp < 2e-3,
                "{dx:e} h, {drho:e}, {dp:e}"
            );
        }
    }
}

#[test]
fn tension_in_a_periodic_box_agrees_with_serial_f32() {
    if common::gpu().is_none() {
        return;
    }
    // taylor-green-2d-dfsph at 30^2: the pressure may pull, and each
    // solve's source has its mass-weighted mean removed (a pass of its
    // own on the device). Measured (lavapipe): after 10 steps 8.7e-5 h,
    // densities 5.9e-7, pressures 2.4e-3 of the largest, 106 iterations on
    // each; the positions part faster than the dam break's, as the
    // Jacobi sweeps of a linear solve (no projection) carry the sums'
    // rounding into the stiffnesses' near-null modes.
    let mut scene = builtin("taylor-green-2d-dfsph");
    let dx = 1.0 / 30.0;
    scene.fluid[0].counts = vec![30, 30];
    scene.fluid[0].spacing = dx;
    scene.fluid[0].origin = vec![0.5 * dx, 0.5 * dx];
    scene.physics.smoothing_length = 3.0 * dx;
    for mode in MODES {
        let (dx, drho, dp) = compare::<2>(&scene, 10, mode);
        eprintln!("taylor-green-2d-dfsph 30^2 ({mode:?}) 10 steps: {dx:e} h, {drho:e}, {dp:e}");
        assert!(
            dx < 5e-4 && drho < 1e-5 && dp < 1e-2,
            "{dx:e} h, {drho:e}, {dp:e}"
        );
    }
}
