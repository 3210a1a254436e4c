//! The wgpu backend for sph (Vulkan only).
//!
//! [`GpuSolver<D>`](GpuSolver) runs the whole step on the device in f32,
//! built from the resolved model (`sph_core::model`): cell hashing with
//! `atomicAdd` counts, a multi-level exclusive scan, scatter into bucket
//! order, density, forces (every pressure form, viscosity model and
//! boundary model), symplectic Euler with the non-penetration guard and the
//! stability check, positions and velocities ping-ponged so that a failed
//! step leaves the last good state. It agrees with `CpuSolver<f32, D,
//! Serial>` (tests/gpu_matches_serial.rs).
//!
//! The shaders are WGSL files under `sph-gpu/shaders/`, composed with
//! naga_oil ([`shaders`]): the model's choices are shader defs, its numbers
//! uniform parameters ([`layout::Params`]), and only the container's SDF is
//! generated ([`geometry_wgsl`]). A step is the model's scheme
//! ([`scheme`]): an ordered list of passes with an iteration construct.
//!
//! Neighbours come from per-step lists with an overflow-and-regrow
//! capacity, or from the 3^D cells on the fly ([`NeighbourMode`]); the
//! particle arrays are reordered into bucket order every
//! `numerics.reorder_every` steps; the CFL step is computed on the device,
//! and steps run in batches with one status readback each.
#![deny(missing_docs)]

mod buffers;
pub mod context;
pub mod geometry_wgsl;
mod gpu_solver;
pub mod layout;
pub mod passes;
pub mod pipelines;
mod probes;
mod readback;
mod resume;
mod scan;
pub mod scheme;
pub mod sdf_eval;
pub mod shaders;
pub mod status;

pub use context::GpuContext;
pub use gpu_solver::{GpuSolver, MAX_SDF_SHAPES};
pub use passes::NeighbourMode;

/// Threads per workgroup of every compute shader, injected into the WGSL
/// as the shader def `WG` (defined here only).
pub const WORKGROUP_SIZE: u32 = 256;
