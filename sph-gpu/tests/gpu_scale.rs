//! Contract: the GPU solver holds the write-up's GPU size (seed-40k) and a
//! 1e6-particle 2D scene, and takes steps with them, on lavapipe within CI
//! time; and a scene that packs hundreds of particles into one cell (where
//! the write-up's fixed per-cell bounds overflowed) gives the CPU's result.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph_core::Solver;
use sph_core::scene::TimeStep;
use sph_cpu::{CpuSolver, Serial};
use sph_gpu::GpuSolver;

use crate::common;
use common::{builtin, ctx, differences};

#[test]
fn seed_40k_runs() {
    if common::gpu().is_none() {
        return;
    }
    let mut s = GpuSolver::<2>::new(&builtin("seed-40k"), ctx()).unwrap();
    for _ in 0..3 {
        s.step().unwrap();
    }
    let snap = s.snapshot().unwrap();
    assert_eq!(snap.len(), 40_000);
    assert!(
        snap.positions
            .iter()
            .all(|x| x.iter().all(|c| c.is_finite()))
    );
}

#[test]
fn a_million_particles_in_2d_run() {
    if common::gpu().is_none() {
        return;
    }
    // dam-break-2d's column at 1000 x 1000 particles, fixed dt (the CFL
    // step at this spacing is ~1e-6 s).
    let mut scene = builtin("dam-break-2d");
    scene.fluid[0].counts = vec![1000, 1000];
    scene.fluid[0].spacing = 1e-4;
    scene.fluid[0].origin = vec![5e-5, 5e-5];
    scene.physics.smoothing_length = 2.6e-4;
    scene.time.step = TimeStep::Fixed { dt: 1e-6 };
    let mut s = GpuSolver::<2>::new(&scene, ctx()).unwrap();
    for _ in 0..2 {
        s.step().unwrap();
    }
    assert_eq!(s.len(), 1_000_000);
    assert!(s.stats().neighbours.mean > 15.0);
}

#[test]
fn many_particles_in_one_cell_agree_with_the_cpu() {
    if common::gpu().is_none() {
        return;
    }
    // 20 x 20 particles 1/40 h apart: 400 particles in one or two cells.
    let mut scene = builtin("seed-1");
    scene.fluid[0].counts = vec![20, 20];
    scene.fluid[0].spacing = 0.02;
    scene.fluid[0].origin = vec![1.4, 1.4];
    scene.time.step = TimeStep::Fixed { dt: 1e-3 };
    let mut cpu = CpuSolver::<f32, 2, Serial>::new(&scene, Serial).unwrap();
    let mut gpu = GpuSolver::<2>::new(&scene, ctx()).unwrap();
    assert_eq!(cpu.stats().neighbours.max, gpu.stats().neighbours.max);
    assert!(
        gpu.stats().neighbours.max >= 300,
        "{:?}",
        gpu.stats().neighbours
    );
    for _ in 0..5 {
        cpu.step().unwrap();
        gpu.step().unwrap();
    }
    let (a, b) = (cpu.snapshot().unwrap(), gpu.snapshot().unwrap());
    let (dx, drho) = differences(&a, &b, scene.physics.smoothing_length);
    // 400-term sums in another order: a few hundred ulps at most.
    assert!(dx < 1e-4 && drho < 1e-4, "{dx:e} h, {drho:e}");
}
