//! The cost of a scene's SDF tree to the GPU backend (issue 15, point 3):
//! the container's SDF is generated into every pass that evaluates it, so
//! the driver's compile grows with the tree.
//! - Contract: a tree of more than `MAX_SDF_SHAPES` shapes (1,000 boxes) is
//!   refused at once, before anything is compiled, with a capacity error
//!   naming both figures.
//! - Measurement (`#[ignore]`, figures in BENCHMARKS.md): compile time
//!   against tree size up to the cap.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::common;

use common::{builtin, gpu};
use sph_core::geometry::SdfSpec;
use sph_core::model::Setup;
use sph_gpu::passes::NeighbourMode;
use sph_gpu::shaders::{ShaderDefs, ShaderLibrary};
use sph_gpu::{GpuContext, GpuSolver, MAX_SDF_SHAPES};
use std::sync::Arc;
use std::time::Instant;

/// seed-1's circle in a union with `k - 1` small boxes far from the fluid.
fn union_of(k: usize) -> sph_core::scene::Scene {
    let mut s = builtin("seed-1");
    let mut of = vec![s.boundary.geometry.clone()];
    for i in 1..k {
        of.push(SdfSpec::InsideBox {
            center: vec![100.0 + 3.0 * i as f64, 100.0],
            half_extents: vec![1.0, 1.0],
        });
    }
    s.boundary.geometry = if k == 1 {
        of.remove(0)
    } else {
        SdfSpec::Union { of }
    };
    s
}

#[test]
fn a_tree_past_the_cap_is_refused_at_once() {
    if gpu().is_none() {
        return;
    }
    let scene = union_of(1000);
    let ctx = common::private_ctx();
    let compiled = ctx.pipelines_compiled();
    let err = GpuSolver::<2>::new(&scene, ctx.clone()).unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(err, sph_core::SolverError::Capacity { .. }),
        "{msg}"
    );
    assert!(
        msg.contains("1000") && msg.contains(&MAX_SDF_SHAPES.to_string()),
        "{msg}"
    );
    assert!(msg.contains("--backend rayon"), "{msg}");
    assert_eq!(
        ctx.pipelines_compiled(),
        compiled,
        "pipelines were compiled for a refused tree"
    );
}

#[test]
#[ignore = "a measurement: compile time against SDF tree size (BENCHMARKS.md)"]
fn compile_time_against_tree_size() {
    if gpu().is_none() {
        return;
    }
    for k in [1usize, 8, 16, 24, MAX_SDF_SHAPES] {
        let scene = union_of(k);
        let setup = Setup::<f32, 2>::new(&scene).unwrap();
        let t0 = Instant::now();
        let mut library = ShaderLibrary::new::<2>(&setup.model.walls.geometry).unwrap();
        let scheme = sph_gpu::scheme::for_model(&setup.model, NeighbourMode::Lists).unwrap();
        let defs = ShaderDefs::for_model(&setup.model, NeighbourMode::Lists);
        for pass in scheme.passes() {
            library.compose(pass, &defs).unwrap();
        }
        let compose = t0.elapsed().as_secs_f64();
        // A fresh device: no pipeline comes from an earlier size's cache.
        let ctx = Arc::new(GpuContext::new().unwrap());
        let t1 = Instant::now();
        let built = GpuSolver::<2>::new(&scene, ctx);
        let total = t1.elapsed().as_secs_f64();
        eprintln!(
            "sdf union of {k:4} shapes: compose + naga {compose:7.2} s, solver built in {total:7.2} s ({})",
            match &built {
                Ok(_) => "ok".to_owned(),
                Err(e) => e.to_string(),
            }
        );
    }
}
