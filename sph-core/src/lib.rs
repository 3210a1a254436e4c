//! The pure mathematics and model of sph: no I/O, no threads, no GPU.
//!
//! - [`Real`] and [`constants`]: the precisions (`f32`, `f64`), the
//!   dimensions (2, 3) and every constant that depends on them.
//! - [`kernels`]: spiky, poly6, viscosity, cubic spline and Wendland C2,
//!   normalised per dimension.
//! - [`eos`]: linear and Tait equations of state.
//! - [`geometry`]: signed distance fields, positive in the fluid.
//! - [`scene`]: the scene model read from TOML, with validation.
//! - [`model`]: the scene interpreted once into the terms a solver computes
//!   ([`model::Model`]), which every backend builds from; [`Domain`], the
//!   simulation box and the one place pair displacements are formed.
//! - [`probes`]: pressure sensors and height gauges, as every backend
//!   samples them.
//! - [`Solver`], [`Snapshot`], [`StepStats`], [`SolverError`]: the contract
//!   every backend implements; [`SolverState`] and [`checkpoint`], the
//!   state a run resumes from and its file.
#![deny(missing_docs)]

mod cfl;
pub mod checkpoint;
pub mod constants;
mod domain;
pub mod eos;
mod error;
pub mod geometry;
pub mod kernels;
mod landing;
pub mod lanes;
pub mod model;
pub mod probes;
mod real;
pub mod scene;
mod snapshot;
mod solver;
mod stage_time;
mod state;
mod stats;

pub use cfl::{bounded_cfl_step, cfl_time_step, diffusion_time_step, landing_step};
pub use domain::{Displace, Domain, OpenAxes};
pub use error::{ParameterError, SolverError};
pub use landing::{LANDING_TOLERANCE, has_landed};
pub use real::Real;
pub use snapshot::Snapshot;
pub use solver::Solver;
pub use stage_time::{StageTime, stage_time_between};
pub use state::{SolverState, StateValues};
pub use stats::{NeighbourStats, SolveStats, StepStats};
