//! The workspace's cross-crate contracts, in one test binary: one link and one set of
//! monomorphised solvers for all of them, where a binary per file cost
//! CI minutes of compiling and linking the same code again. Each module
//! states its contract; run one with `cargo test --test integration MODULE::`.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod builtin_scenes_run;
mod channel_flows;
mod conformance;
mod dam_break_front;
mod gpu_backend;
mod hydrostatic_tank;
mod lobovsky;
mod parallel_path_parity;
mod particle_volume;
mod periodic_domain;
mod precision_divergence;
mod probes;
mod taylor_green;
pub(crate) mod viscous_shear_wave;
