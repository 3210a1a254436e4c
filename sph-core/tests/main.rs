//! sph-core's contracts, in one test binary: one link and one set of
//! monomorphised solvers for all of them, where a binary per file cost
//! CI minutes of compiling and linking the same code again. Each module
//! states its contract; run one with `cargo test -p sph-core --test integration MODULE::`.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod eos_properties;
mod kernel_lanes;
mod kernel_properties;
mod scene_validation;
mod sdf_properties;
mod support;
