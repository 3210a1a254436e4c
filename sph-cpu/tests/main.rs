//! sph-cpu's contracts, in one test binary: one link and one set of
//! monomorphised solvers for all of them, where a binary per file cost
//! CI minutes of compiling and linking the same code again. Each module
//! states its contract; run one with `cargo test -p sph-cpu --test integration MODULE::`.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod continuity_density;
mod dfsph;
mod neighbour_search_equals_brute_force;
mod relaxation_scheme_converges;
