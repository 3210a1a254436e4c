//! Contract: the model's numbers are uniform parameters, not shader text,
//! so a resized or re-parameterised scene composes the same shaders and a
//! context compiles each pipeline once: after dam-break-2d, the same scene
//! at another resolution (h, masses, fixed dt) and with other constants
//! (rest density, speed of sound, viscosity, gravity) compiles nothing new,
//! and still steps as the CPU does. A scene that makes another choice
//! (another kernel) compiles only the passes that choice touches.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph_core::Solver;
use sph_core::eos::EosSpec;
use sph_core::kernels::KernelKind;
use sph_core::scene::{Scene, TimeStep, ViscositySpec};
use sph_cpu::{CpuSolver, Serial};
use sph_gpu::GpuSolver;

use crate::common;
use common::{builtin, differences};

fn resized(scene: &Scene, factor: f64) -> Scene {
    let mut s = scene.clone();
    let block = &mut s.fluid[0];
    block.spacing *= factor;
    block.counts = block
        .counts
        .iter()
        .map(|&c| (c as f64 / factor).round() as u64)
        .collect();
    block.origin = block.origin.iter().map(|_| 0.5 * block.spacing).collect();
    s.physics.smoothing_length *= factor;
    s
}

#[test]
fn resized_and_reparameterised_scenes_reuse_their_pipelines() {
    if common::gpu().is_none() {
        return;
    }
    let ctx = common::private_ctx();
    let mut base = builtin("dam-break-2d");
    base.time.step = TimeStep::Fixed { dt: 1e-4 };
    let first = GpuSolver::<2>::new(&base, ctx.clone()).unwrap();
    let compiled = ctx.pipelines_compiled();
    drop(first);
    let mut other = resized(&base, 1.25);
    other.time.step = TimeStep::Fixed { dt: 1.2e-4 };
    other.physics.rest_density = 998.0;
    other.physics.eos = Some(EosSpec::Tait {
        sound_speed: 18.0,
        gamma: 7.0,
        clamp_negative: true,
    });
    other.physics.gravity = vec![0.5, -9.0];
    if let ViscositySpec::Monaghan { alpha, .. } = &mut other.physics.viscosity {
        *alpha *= 2.0;
    }
    let mut gpu = GpuSolver::<2>::new(&other, ctx.clone()).unwrap();
    assert_eq!(
        ctx.pipelines_compiled(),
        compiled,
        "another resolution and other constants compiled new pipelines"
    );
    let mut cpu = CpuSolver::<f32, 2, Serial>::new(&other, Serial).unwrap();
    for _ in 0..10 {
        cpu.step().unwrap();
    }
    gpu.steps(10, None).unwrap();
    let (dx, drho) = differences(
        &cpu.snapshot().unwrap(),
        &gpu.snapshot().unwrap(),
        other.physics.smoothing_length,
    );
    assert!(dx < 1e-4 && drho < 1e-4, "{dx:e} h, {drho:e}");
    let mut kernel = other.clone();
    kernel.physics.kernels.pressure = KernelKind::CubicSpline;
    let _ = GpuSolver::<2>::new(&kernel, ctx.clone()).unwrap();
    let new = ctx.pipelines_compiled() - compiled;
    eprintln!("{compiled} pipelines for dam-break-2d; another pressure kernel adds {new}");
    assert!(new >= 1 && new < compiled, "{new} of {compiled}");
}
