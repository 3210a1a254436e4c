//! sph: smoothed-particle hydrodynamics in 2D and 3D.
//!
//! This facade re-exports the workspace's library crates:
//! [`core`] (kernels, equations of state, geometry, the scene model and the
//! [`Solver`](core::Solver) trait) and [`boundaries`] (how fluid meets
//! walls). The serial, rayon and wgpu backends arrive with their own issues,
//! with a `Backend` choice here.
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

pub use sph_boundaries as boundaries;
pub use sph_core as core;
