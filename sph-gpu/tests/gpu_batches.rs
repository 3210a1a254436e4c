//! Contract: the device-side step control behaves as the CPU's step loop.
//! Batched steps (`steps`, `advance_to`) agree with the CPU; a time limit is
//! landed on exactly; neighbour lists that overflow are regrown and the step
//! taken again, never truncated; reordering the particle arrays keeps
//! snapshots in original order; a blow-up inside a batch is reported at the
//! CPU's step with the last good state kept.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph_core::scene::TimeStep;
use sph_core::{Solver, SolverError};
use sph_cpu::{CpuSolver, Serial};
use sph_gpu::{GpuSolver, NeighbourMode};

use crate::common;
use common::{builtin, ctx, differences};

#[test]
fn lists_regrow_when_particles_crowd_and_match_the_cpu() {
    if common::gpu().is_none() {
        return;
    }
    // seed-1 starts at a tenth of its rest density and collapses: the
    // neighbour counts grow past the lists' first capacity.
    let scene = builtin("seed-1");
    let mut cpu = CpuSolver::<f32, 2, Serial>::new(&scene, Serial).unwrap();
    let mut gpu = GpuSolver::<2>::with_mode(&scene, ctx(), NeighbourMode::Lists).unwrap();
    let first = gpu.neighbour_capacity();
    let mut max = 0;
    for _ in 0..20 {
        let (a, b) = (cpu.step().unwrap(), gpu.step().unwrap());
        assert_eq!(a.neighbours.max, b.neighbours.max);
        max = max.max(b.neighbours.max);
    }
    eprintln!(
        "seed-1: capacity {first} -> {}, {} regrows, most neighbours {max}",
        gpu.neighbour_capacity(),
        gpu.regrows()
    );
    assert!(gpu.regrows() >= 1, "the lists never overflowed");
    assert!(gpu.neighbour_capacity() >= max);
    let (dx, drho) = differences(
        &cpu.snapshot().unwrap(),
        &gpu.snapshot().unwrap(),
        scene.physics.smoothing_length,
    );
    // seed-1's bound (tests/gpu_matches_serial.rs).
    assert!(dx < 1e-3 && drho < 1e-4, "{dx:e} h, {drho:e}");
}

#[test]
fn batched_cfl_steps_land_on_the_end_time_like_the_cpu() {
    if common::gpu().is_none() {
        return;
    }
    let scene = builtin("dam-break-2d");
    let t = 0.01;
    let mut cpu = CpuSolver::<f32, 2, Serial>::new(&scene, Serial).unwrap();
    let mut gpu = GpuSolver::<2>::new(&scene, ctx()).unwrap();
    let a = cpu.advance_to(t).unwrap();
    let b = gpu.advance_to(t).unwrap();
    assert_eq!(gpu.time(), t);
    assert!(
        a.step.abs_diff(b.step) <= 1,
        "{} vs {} steps",
        a.step,
        b.step
    );
    // The largest step (the last, shortened one, differs between them).
    assert!(
        (a.dt_max - b.dt_max).abs() <= 1e-3 * a.dt_max,
        "dt_max {} vs {}",
        a.dt_max,
        b.dt_max
    );
    // Over 86 steps a few particles at the walls amplify rounding: the
    // CPU's own f32 and f64 runs part by ~3e-2 h (measured). The GPU may
    // differ from serial f32 by at most twice that, plus 1e-4 h.
    let mut f64_run = CpuSolver::<f64, 2, Serial>::new(&scene, Serial).unwrap();
    f64_run.advance_to(t).unwrap();
    let h = scene.physics.smoothing_length;
    let reference = cpu.snapshot().unwrap();
    let (dx, _) = differences(&reference, &gpu.snapshot().unwrap(), h);
    let (d64, _) = differences(&reference, &f64_run.snapshot().unwrap(), h);
    eprintln!(
        "dam-break-2d to t = {t}: {} steps, gpu {dx:.3e} h, f64 {d64:.3e} h from serial f32",
        b.step
    );
    assert!(dx < 2.0 * d64 + 1e-4, "{dx:e} h against {d64:e} h");
}

#[test]
fn reordering_every_step_keeps_original_order() {
    if common::gpu().is_none() {
        return;
    }
    let mut scene = builtin("dam-break-2d");
    scene.time.step = TimeStep::Fixed { dt: 1e-4 };
    scene.numerics.reorder_every = 1;
    let mut cpu = CpuSolver::<f32, 2, Serial>::new(&scene, Serial).unwrap();
    let mut gpu = GpuSolver::<2>::new(&scene, ctx()).unwrap();
    for _ in 0..20 {
        cpu.step().unwrap();
    }
    gpu.steps(20, None).unwrap();
    let (a, b) = (cpu.snapshot().unwrap(), gpu.snapshot().unwrap());
    assert_eq!(b.ids, (0..b.len() as u32).collect::<Vec<_>>());
    let (dx, drho) = differences(&a, &b, scene.physics.smoothing_length);
    assert!(dx < 1e-4 && drho < 1e-4, "{dx:e} h, {drho:e}");
}

#[test]
fn a_blow_up_inside_a_batch_stops_at_the_cpus_step_with_the_last_good_state() {
    if common::gpu().is_none() {
        return;
    }
    // dam-break-2d with a fixed dt 50 times its CFL step.
    let mut scene = builtin("dam-break-2d");
    scene.time.step = TimeStep::Fixed { dt: 6e-3 };
    let mut cpu = CpuSolver::<f32, 2, Serial>::new(&scene, Serial).unwrap();
    let mut gpu = GpuSolver::<2>::new(&scene, ctx()).unwrap();
    let step_of = |e: SolverError| match e {
        SolverError::Unstable { step, .. } => step,
        other => panic!("expected Unstable, got {other}"),
    };
    let a = step_of(cpu.steps(60, None).unwrap_err());
    let b = step_of(gpu.steps(60, None).unwrap_err());
    eprintln!("blow-up at step {a} (cpu), {b} (gpu)");
    assert_eq!(a, b);
    let snap = gpu.snapshot().unwrap();
    assert_eq!(snap.step, b - 1);
    assert!(
        snap.positions
            .iter()
            .chain(&snap.velocities)
            .all(|x| x.iter().all(|c| c.is_finite()))
    );
}
