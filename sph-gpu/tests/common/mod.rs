//! Shared helpers of the GPU tests: one device for the whole test binary
//! (and a private one for tests that count what it compiles),
//! built-in scenes, and the differences between two snapshots.
#![allow(dead_code, clippy::unwrap_used)]

use sph_core::scene::Scene;
use sph_gpu::GpuContext;
use std::sync::{Arc, OnceLock};

/// The device, opened once; `None` where there is none: each test then
/// returns at once, after one notice (a failure where `SPH_REQUIRE_GPU` is
/// set, as in CI; see `sph_test_support::gpu`).
pub fn gpu() -> Option<Arc<GpuContext>> {
    static CTX: OnceLock<Option<Arc<GpuContext>>> = OnceLock::new();
    CTX.get_or_init(|| {
        sph_test_support::gpu::or_skip(GpuContext::new().map(Arc::new), "the sph-gpu tests")
    })
    .clone()
}

/// The device, in a test that asked [`gpu`] first.
pub fn ctx() -> Arc<GpuContext> {
    gpu().unwrap_or_else(|| panic!("a GPU test must return when gpu() is None"))
}

/// A device of the test's own, in a test that asked [`gpu`] first: a test
/// that counts the pipelines a context compiles must not share its context
/// with the tests running beside it in the same binary.
pub fn private_ctx() -> Arc<GpuContext> {
    Arc::new(GpuContext::new().unwrap())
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

#[allow(unused_imports)] // not every test module compares snapshots
pub use sph_test_support::compare::differences;
