//! Contract: the GPU solver's state agrees with `CpuSolver<f32, D, Serial>`
//! on the same scene: the same neighbour counts (min, mean, max) and
//! densities to 1e-4 relative at step 0, and after 20 steps positions
//! within 1e-4 h and densities to 1e-4 relative.
//!
//! Why these tolerances: both compute in f32, but the device sums
//! neighbours in another order (atomics fill the cells) and may fuse
//! multiply-adds, so they differ by a few ulps per operation, which a smooth
//! flow carries along without growth. seed-1 is not smooth: its lattice
//! starts at a tenth of the rest density and collapses violently, and
//! rounding differences grow about e-fold every three steps (CPU f32 against
//! f64: 7e-6 h after 10 steps, 0.2 h after 50; see
//! tests/precision_divergence.rs). Its bound is 1e-4 h at step 10 and
//! 1e-3 h at step 20 (measured: 1.3e-4 h).
//!
//! Without a Vulkan adapter these tests fail loudly with the device error.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph_core::Solver;
use sph_core::scene::{Scene, TimeStep};
use sph_cpu::{CpuSolver, Serial};
use sph_gpu::{GpuContext, GpuSolver};
use std::sync::{Arc, OnceLock};

fn ctx() -> Arc<GpuContext> {
    static CTX: OnceLock<Arc<GpuContext>> = OnceLock::new();
    CTX.get_or_init(|| {
        Arc::new(GpuContext::new().unwrap_or_else(|e| panic!("GPU tests could not run: {e}")))
    })
    .clone()
}

/// Max position difference (in h) and max relative density difference
/// after `steps` steps.
fn compare<const D: usize>(scene: &Scene, steps: u64) -> (f64, f64) {
    let mut cpu = CpuSolver::<f32, D, Serial>::new(scene, Serial).unwrap();
    let mut gpu = GpuSolver::<D>::new(scene, ctx()).unwrap();
    if steps == 0 {
        let (a, b) = (cpu.stats().neighbours, gpu.stats().neighbours);
        assert_eq!(
            (a.min, a.max),
            (b.min, b.max),
            "{}: neighbour counts differ at step 0",
            scene.name
        );
        assert!(
            (a.mean - b.mean).abs() < 1e-9,
            "{}: mean neighbours {} vs {}",
            scene.name,
            a.mean,
            b.mean
        );
    }
    for _ in 0..steps {
        cpu.step().unwrap();
        gpu.step().unwrap();
    }
    let (a, b) = (cpu.snapshot().unwrap(), gpu.snapshot().unwrap());
    let h = scene.physics.smoothing_length;
    let dx = (0..a.len())
        .map(|k| (a.positions[k] - b.positions[k]).norm())
        .fold(0.0, f64::max)
        / h;
    let drho = (0..a.len())
        .map(|k| ((a.densities[k] - b.densities[k]) / a.densities[k]).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "{}: after {steps} steps max |dx| = {dx:.3e} h, max density difference {drho:.3e}",
        scene.name
    );
    (dx, drho)
}

fn builtin(name: &str) -> Scene {
    let text = std::fs::read_to_string(format!(
        "{}/../scenes/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    Scene::from_toml_str(&text).unwrap()
}

fn with_fixed_dt(mut scene: Scene, dt: f64) -> Scene {
    scene.time.step = TimeStep::Fixed { dt };
    scene
}

#[test]
fn seed_scenes_agree_with_serial_f32() {
    for name in ["seed-1", "seed-2", "seed-3"] {
        let scene = builtin(name);
        let (_, drho0) = compare::<2>(&scene, 0);
        assert!(drho0 < 1e-4, "{name} step 0: densities differ by {drho0:e}");
        let bound = if name == "seed-1" { 1e-3 } else { 1e-4 };
        let (dx, drho) = compare::<2>(&scene, 20);
        assert!(
            dx < bound,
            "{name}: positions differ by {dx:e} h after 20 steps"
        );
        assert!(drho < 1e-4, "{name}: densities differ by {drho:e}");
    }
    let (dx10, _) = compare::<2>(&builtin("seed-1"), 10);
    assert!(
        dx10 < 1e-4,
        "seed-1: positions differ by {dx10:e} h after 10 steps"
    );
}

#[test]
fn dam_break_2d_agrees_with_serial_f32() {
    // The GPU backend takes fixed steps; the CFL step of this scene is ~1.2e-4.
    let scene = with_fixed_dt(builtin("dam-break-2d"), 1e-4);
    let (_, drho0) = compare::<2>(&scene, 0);
    assert!(drho0 < 1e-4);
    let (dx, drho) = compare::<2>(&scene, 20);
    assert!(dx < 1e-4 && drho < 1e-4, "dam-break-2d: {dx:e} h, {drho:e}");
}

#[test]
fn bowl_3d_agrees_with_serial_f32() {
    let scene = with_fixed_dt(builtin("bowl-3d"), 4e-4);
    let (_, drho0) = compare::<3>(&scene, 0);
    assert!(drho0 < 1e-4);
    let (dx, drho) = compare::<3>(&scene, 20);
    assert!(dx < 1e-4 && drho < 1e-4, "bowl-3d: {dx:e} h, {drho:e}");
}

#[test]
fn cfl_steps_agree_with_serial_f32() {
    // dam-break-2d as shipped: CFL steps chosen from the same speeds and
    // accelerations (up to f32 rounding) as the CPU's.
    let scene = builtin("dam-break-2d");
    let mut cpu = CpuSolver::<f32, 2, Serial>::new(&scene, Serial).unwrap();
    let mut gpu = GpuSolver::<2>::new(&scene, ctx()).unwrap();
    for _ in 0..20 {
        let (a, b) = (cpu.step().unwrap(), gpu.step().unwrap());
        assert!(
            (a.dt - b.dt).abs() <= 1e-4 * a.dt,
            "dt {} vs {}",
            a.dt,
            b.dt
        );
    }
    let (a, b) = (cpu.snapshot().unwrap(), gpu.snapshot().unwrap());
    let h = scene.physics.smoothing_length;
    let dx = (0..a.len())
        .map(|k| (a.positions[k] - b.positions[k]).norm())
        .fold(0.0, f64::max)
        / h;
    eprintln!("dam-break-2d (CFL): after 20 steps max |dx| = {dx:.3e} h");
    assert!(dx < 1e-4, "{dx:e} h");
}
