//! Serial and rayon CPU backends for sph: one code path, two executors.
//!
//! [`CpuSolver<T, D, X>`](CpuSolver) implements [`sph_core::Solver`] for
//! precision `T` (`f32`, `f64`), dimension `D` (2, 3) and executor `X`
//! ([`Serial`] or [`Rayon`]). The executor only drives loops over fixed-size
//! chunks of particles; every per-particle function is shared, so rayon
//! results are bitwise identical to serial results for any thread count.
#![deny(missing_docs)]

mod cpu_solver;
pub mod executor;
pub mod neighbour_search;
pub mod physics;
mod probes;
pub mod reorder;
mod resume;
pub mod scheme;
pub mod spatial_hash;
mod step;

pub use cpu_solver::CpuSolver;
pub use executor::{Executor, Rayon, Serial};
