//! Shared helpers of the GPU tests: one device for the whole test binary,
//! built-in scenes, and the differences between two snapshots.
#![allow(dead_code, clippy::unwrap_used)]

use sph_core::scene::Scene;
use sph_gpu::GpuContext;
use std::sync::{Arc, OnceLock};

/// The device, opened once; without a Vulkan adapter the test fails loudly.
pub fn ctx() -> Arc<GpuContext> {
    static CTX: OnceLock<Arc<GpuContext>> = OnceLock::new();
    CTX.get_or_init(|| {
        Arc::new(GpuContext::new().unwrap_or_else(|e| panic!("GPU tests could not run: {e}")))
    })
    .clone()
}

/// A built-in scene from `scenes/`.
pub fn builtin(name: &str) -> Scene {
    let text = std::fs::read_to_string(format!(
        "{}/../scenes/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    Scene::from_toml_str(&text).unwrap()
}

#[allow(unused_imports)] // not every test binary compares snapshots
pub use sph_test_support::compare::differences;
