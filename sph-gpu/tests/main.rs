//! sph-gpu's contracts, in one test binary: one link and one set of
//! monomorphised solvers for all of them, where a binary per file cost
//! CI minutes of compiling and linking the same code again. Each module
//! states its contract; run one with `cargo test -p sph-gpu --test integration MODULE::`.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;
mod device_errors;
mod gpu_batches;
mod gpu_dfsph;
mod gpu_matches_serial;
mod gpu_scale;
mod pipelines_are_reused;
mod sdf_compile_cost;
mod sdf_wgsl_matches_cpu;
mod shader_layouts_match_the_host;
mod shaders_validate_without_a_device;
#[path = "../../sph-core/tests/support/mod.rs"]
mod support;
