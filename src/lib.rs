//! sph: smoothed-particle hydrodynamics in 2D and 3D.
//!
//! This facade re-exports the workspace's library crates:
//! [`core`] (kernels, equations of state, geometry, the scene model and the
//! [`Solver`](core::Solver) trait), [`boundaries`] (how fluid meets walls)
//! [`cpu`] (serial and rayon solvers) and [`gpu`] (wgpu), and turns a scene into a solver
//! by [`Backend`] and [`Precision`] with [`SolverBuilder`]. The built-in
//! scenes are in [`scenes`]; error measures against exact and experimental
//! results in [`validation`]; what a run needs in memory in [`memory`].
//!
//! # Example
//! ```
//! use sph::core::scene::Scene;
//! let scene = Scene::from_toml_str(include_str!("../sph-core/tests/data/minimal_2d.toml")).unwrap();
//! let walls = sph::boundaries::Walls::<f64, 2>::from_scene(&scene).unwrap();
//! assert_eq!(scene.particle_count(), 16);
//! assert!(walls.range() > 0.0);
//! ```
#![deny(missing_docs)]

mod backend;
pub mod memory;
pub mod scenes;
pub mod validation;

pub use backend::{AnySolver, Backend, Precision, SolverBuilder};
pub use sph_boundaries as boundaries;
pub use sph_core as core;
pub use sph_cpu as cpu;
pub use sph_gpu as gpu;
