//! Contract: the boundary SDF emitted as WGSL and evaluated on the device
//! (Vulkan; Mesa's lavapipe without a GPU) gives the CPU `SdfTree`'s
//! distance and gradient in f32, for random primitives and CSG trees in 2D
//! and 3D. Tolerance: f32 rounding of coordinates of size ~3 (1e-5
//! absolute on phi); gradients are compared where the field is smooth
//! (away from seams, where either side's gradient is valid).
//!
//! Without any Vulkan adapter these tests fail loudly with the device
//! error: CI installs mesa-vulkan-drivers so that they run.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::support;

use nalgebra::SVector;
use proptest::prelude::*;
use sph_core::geometry::{Sdf, SdfSpec};
use sph_gpu::{GpuContext, sdf_eval};
use std::sync::OnceLock;

/// The device, opened once; `None` (each test returns at once, after one
/// notice) where there is none and `SPH_REQUIRE_GPU` is not set.
fn gpu() -> Option<&'static GpuContext> {
    static CTX: OnceLock<Option<GpuContext>> = OnceLock::new();
    CTX.get_or_init(|| sph_test_support::gpu::or_skip(GpuContext::new(), "the WGSL SDF tests"))
        .as_ref()
}

fn check<const D: usize>(spec: &SdfSpec, points: &[[f64; D]]) -> Result<(), TestCaseError> {
    let cpu = spec.build::<f64, D>().unwrap();
    let pts: Vec<[f32; D]> = points.iter().map(|p| p.map(|c| c as f32)).collect();
    let Some(ctx) = gpu() else {
        return Ok(());
    };
    let gpu = sdf_eval::evaluate::<D>(ctx, spec, &pts).unwrap();
    for (p, (phi, grad)) in pts.iter().zip(&gpu) {
        let x = SVector::<f64, D>::from_fn(|k, _| f64::from(p[k]));
        let (want, g) = cpu.distance_and_gradient(&x);
        prop_assert!(
            (f64::from(*phi) - want).abs() < 1e-5,
            "{spec:?} at {p:?}: device {phi} vs cpu {want}"
        );
        // Near a seam the two sides may pick different branches; compare
        // gradients only where a small move does not change the branch.
        let e = 1e-3;
        let smooth = (0..D).all(|k| {
            let mut d = SVector::<f64, D>::zeros();
            d[k] = e;
            (cpu.gradient(&(x + d)) - g).norm() < 1e-2 && (cpu.gradient(&(x - d)) - g).norm() < 1e-2
        });
        if smooth {
            let dg: f64 = (0..D)
                .map(|k| (f64::from(grad[k]) - g[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            prop_assert!(
                dg < 1e-4,
                "{spec:?} at {p:?}: device gradient {grad:?} vs cpu {g:?}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn wgsl_sdf_matches_cpu_2d(spec in support::tree::<2>(), points in prop::collection::vec(support::point::<2>(3.0), 64)) {
        check::<2>(&spec, &points)?;
    }

    #[test]
    fn wgsl_sdf_matches_cpu_3d(spec in support::tree::<3>(), points in prop::collection::vec(support::point::<3>(3.0), 64)) {
        check::<3>(&spec, &points)?;
    }
}

#[test]
fn the_context_names_its_adapter() {
    let Some(ctx) = gpu() else {
        return;
    };
    let d = ctx.describe();
    assert!(!d.is_empty());
    eprintln!("GPU tests on: {d}");
}
