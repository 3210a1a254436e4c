//! The wgpu backend for sph (Vulkan only).
//!
//! [`GpuSolver<D>`](GpuSolver) runs the whole step on the device in f32:
//! cell hashing with `atomicAdd` counts, a multi-level exclusive scan,
//! scatter into bucket order, density, forces (every pressure form,
//! viscosity model and boundary model, the SDF emitted as WGSL from the
//! scene), symplectic Euler with the non-penetration guard and the stability
//! check, positions and velocities ping-ponged so that a failed step leaves
//! the last good state. Shaders are specialised per scene ([`step_wgsl`]).
//! It agrees with `CpuSolver<f32, D, Serial>` (tests/gpu_matches_serial.rs).
//!
//! Neighbours come from per-step lists with an overflow-and-regrow
//! capacity, or from the 3^D cells on the fly ([`NeighbourMode`]); the
//! particle arrays are reordered into bucket order every
//! `numerics.reorder_every` steps; the CFL step is computed on the device,
//! and steps run in batches with one status readback each.
#![deny(missing_docs)]

mod buffers;
pub mod context;
mod gpu_solver;
pub mod kernels_wgsl;
pub mod layout;
pub mod passes;
mod pipelines;
mod readback;
mod scan;
pub mod sdf_eval;
pub mod sdf_wgsl;
mod status;
pub mod step_wgsl;

pub use context::GpuContext;
pub use gpu_solver::GpuSolver;
pub use passes::NeighbourMode;

/// Threads per workgroup of every compute shader, injected into the WGSL
/// (defined here only).
pub const WORKGROUP_SIZE: u32 = 256;
