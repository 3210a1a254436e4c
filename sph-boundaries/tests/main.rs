//! sph-boundaries' contracts, in one test binary: one link and one set of
//! monomorphised solvers for all of them, where a binary per file cost
//! CI minutes of compiling and linking the same code again. Each module
//! states its contract; run one with `cargo test -p sph-boundaries --test integration MODULE::`.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod boundary_properties;
mod layered_walls;
#[path = "../../sph-core/tests/support/mod.rs"]
mod support;
mod wall_friction;
