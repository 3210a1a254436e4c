//! Time-stepping schemes: a step as an ordered list of named stages, with
//! an iteration construct for implicit solvers.
//!
//! [`wcsph`] is today's explicit weakly compressible step;
//! [`relaxation`] is a test scheme for the iteration construct (it moves
//! no particle).

mod layer;
pub mod relaxation;
pub mod wcsph;

pub use layer::{Iteration, IterationReport, Node, Scheme, Stage, StageFn};
