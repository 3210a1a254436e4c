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
//! Not yet (issue 5 goes on): CFL steps on the device (fixed dt only; a CFL
//! scene is refused with a clear error), precomputed neighbour lists with
//! overflow-and-regrow (neighbours are found on the fly over the 3^D cells),
//! periodic reordering, and benchmarks.
#![deny(missing_docs)]

pub mod context;
mod gpu_solver;
pub mod kernels_wgsl;
pub mod layout;
mod pipelines;
mod readback;
mod scan;
pub mod sdf_eval;
pub mod sdf_wgsl;
pub mod step_wgsl;

pub use context::GpuContext;
pub use gpu_solver::GpuSolver;

/// Threads per workgroup of every compute shader, injected into the WGSL
/// (defined here only).
pub const WORKGROUP_SIZE: u32 = 256;
