//! Contract: the facade builds the GPU solver for `Backend::Gpu` in f32 and
//! refuses f64 with a message that says the GPU computes in f32; the GPU
//! solver behind the `Solver` trait agrees with serial f32 (the detailed
//! conformance suite is sph-gpu/tests/gpu_matches_serial.rs).

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph::core::scene::Scene;
use sph::{Backend, Precision, SolverBuilder};

#[test]
fn gpu_backend_through_the_facade() {
    let scene = Scene::from_toml_str(sph::scenes::builtin("seed-2").unwrap()).unwrap();
    let Err(err) = SolverBuilder::new(Backend::Gpu, Precision::F64).build::<2>(&scene) else {
        panic!("f64 on the GPU was accepted");
    };
    assert!(err.to_string().contains("computes in f32"), "{err}");
    let Some(mut gpu) = sph_test_support::gpu::or_skip(
        SolverBuilder::new(Backend::Gpu, Precision::F32).build::<2>(&scene),
        "the facade's GPU test",
    ) else {
        return;
    };
    let mut cpu = SolverBuilder::new(Backend::Serial, Precision::F32)
        .build::<2>(&scene)
        .unwrap();
    assert_eq!(gpu.backend(), "gpu");
    for _ in 0..10 {
        gpu.step().unwrap();
        cpu.step().unwrap();
    }
    let (a, b) = (gpu.snapshot().unwrap(), cpu.snapshot().unwrap());
    let dx = (0..a.len())
        .map(|k| (a.positions[k] - b.positions[k]).norm())
        .fold(0.0, f64::max);
    assert!(dx < 1e-4 * scene.physics.smoothing_length, "{dx:e}");
}
