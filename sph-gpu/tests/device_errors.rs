//! Contract: every way the device can fall short is a `SolverError` that
//! says what was needed: a particle count beyond the device's buffer
//! limits names the most it could take; a scene that is not valid is
//! refused before any device work. (No Vulkan adapter at all, and a GL-only
//! machine, are checked end to end in sph-cli/tests/gpu_backend.rs by
//! hiding the Vulkan driver; f64 is refused by the facade, tests/gpu_backend.rs.)

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph_core::SolverError;
use sph_gpu::{GpuContext, GpuSolver};

use crate::common;
use common::builtin;
use std::sync::Arc;

#[test]
fn too_many_particles_for_the_device_says_how_many_fit() {
    if common::gpu().is_none() {
        return;
    }
    // A device that binds at most 64 KiB per buffer holds 4096 particles
    // (16 bytes of position each); seed-40k needs 40000.
    let limits = wgpu::Limits {
        max_storage_buffer_binding_size: 1 << 16,
        ..wgpu::Limits::downlevel_defaults()
    };
    let ctx = Arc::new(
        GpuContext::with_limits(Some(limits))
            .unwrap_or_else(|e| panic!("GPU tests could not run: {e}")),
    );
    match GpuSolver::<2>::new(&builtin("seed-40k"), ctx) {
        Err(SolverError::Capacity {
            needed,
            limit,
            hint,
            ..
        }) => {
            assert_eq!(needed, 40_000);
            assert!(limit < 40_000 && limit > 0, "limit {limit}");
            assert!(hint.contains("65536 bytes"), "{hint}");
        }
        other => panic!("expected a capacity error, got {other:?}"),
    }
}

#[test]
fn invalid_scene_is_refused_before_device_work() {
    if common::gpu().is_none() {
        return;
    }
    let mut scene = builtin("seed-1");
    scene.physics.smoothing_length = -1.0;
    let ctx = common::ctx();
    let err = GpuSolver::<2>::new(&scene, ctx).unwrap_err();
    assert!(
        err.to_string().contains("physics.smoothing_length"),
        "{err}"
    );
}
