//! The sph command line's contracts, in one test binary: one link and one set of
//! monomorphised solvers for all of them, where a binary per file cost
//! CI minutes of compiling and linking the same code again. Each module
//! states its contract; run one with `cargo test -p sph-cli --test integration MODULE::`.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod bench_writes_its_outputs;
mod common;
mod gpu_backend;
mod instability_is_reported;
mod interrupt_leaves_readable_run;
mod invalid_scene_files;
mod memory_limits;
mod probes_csv;
mod render_draws_runs;
mod report_quick;
mod resume_a_run;
mod run_directory_owns_itself;
mod run_writes_run_directory;
mod scene_input_never_panics;
