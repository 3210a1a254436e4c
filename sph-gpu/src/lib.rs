//! The wgpu backend for sph (Vulkan only).
//!
//! In progress (issue 5). What is here and tested: [`GpuContext`] (device
//! creation with clear errors when no Vulkan adapter exists), the boundary
//! SDF tree emitted as WGSL from the scene's `SdfSpec` ([`sdf_wgsl`]) and its
//! device evaluation ([`sdf_eval`]), checked against the CPU's `SdfTree`. The
//! solver itself (`GpuSolver`) is not built yet, and `Backend::Gpu` still
//! reports that it is not part of this build.
#![deny(missing_docs)]

pub mod context;
mod readback;
pub mod sdf_eval;
pub mod sdf_wgsl;

pub use context::GpuContext;

/// Threads per workgroup of every compute shader, injected into the WGSL
/// (defined here only).
pub const WORKGROUP_SIZE: u32 = 256;
