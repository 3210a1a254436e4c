//! Equations of state: pressure from density.

mod equation_of_state;
mod linear;
mod tait;

pub use equation_of_state::{Eos, EosSpec};
pub use linear::Linear;
pub use tait::Tait;
