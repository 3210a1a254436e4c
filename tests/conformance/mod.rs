//! The conformance suite: the physics contracts every backend must keep,
//! run from one place over every backend present ([`backends`]): serial
//! and rayon, and the GPU wherever a Vulkan adapter exists (CI installs
//! Mesa's software driver and requires it; elsewhere, without an adapter,
//! the GPU is left out with a notice: `sph_test_support::gpu`).
//!
//! - [`momentum`]: pairwise antisymmetric forces conserve momentum to the
//!   precision's round-off.
//! - [`hard_cases`]: numerically hard scenes end finite and in their
//!   container, or with the solver's own `Unstable` error.
//! - [`seed_containers`]: the write-up's configurations stay in their
//!   circle for 2000 steps, densities in their bands.
//! - [`stability_guard`]: a blow-up is `Unstable` with step, particle and
//!   quantity, and the last good state stays readable.
//! - [`hydrostatic_settling`]: a short tank settles to the hydrostatic
//!   pressure.
//! - [`outside_count`]: the statistics' count of particles inside the
//!   solid follows the particles, taken as the step moves them.
//! - [`relaxation`]: the scheme layer's iteration construct converges to
//!   its tolerance with the same count on every backend.
//! - [`dfsph`]: DFSPH's solves reach their tolerances on every backend,
//!   and its hard cases (a fast impact, one cell, a thin film, CFL 0.6)
//!   end finite and in their containers.
//! - [`diffusion_limit`]: the continuity density's diffusion steps stably
//!   (the CFL step's diffusion limit) where the densities have expanded.
//! - [`resume`]: a run resumed from a checkpoint takes the steps the run
//!   that wrote it would have taken (bitwise on the CPU).

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

pub(crate) mod backends;
mod dfsph;
mod diffusion_limit;
mod hard_cases;
mod hydrostatic_settling;
mod momentum;
mod outside_count;
mod relaxation;
mod resume;
mod seed_containers;
mod stability_guard;
