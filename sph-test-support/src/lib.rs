//! Shared test support for the sph workspace: the random-scene strategies
//! every property test draws from ([`scenes`]), and snapshot comparisons
//! ([`compare`]), and what a GPU test does without a driver ([`gpu`]). One copy, so that a new physics choice is drawn by every
//! suite once it is added here.
#![deny(missing_docs)]

pub mod compare;
pub mod gpu;
pub mod scenes;
