//! Per-particle physics, written once as pure functions over a neighbour
//! slice. Executors only decide which particles a thread handles; schemes
//! decide which functions a step calls.

mod density;
mod forces;
mod pair_sums;
mod pairs;
mod shifting;

pub use density::{
    densities, density, density_rate, listed_densities, lists_and_densities, weighted_densities,
};
pub(crate) use forces::force_state;
pub use forces::{
    Own, State, pressure_acceleration, pressure_pair, viscosity_acceleration, viscosity_pair,
};
pub use pair_sums::{PairSums, Terms, pair_sums};
pub use pairs::{Pair, for_each_pair};
pub use shifting::{Shift, ShiftState, shift};
pub use sph_core::cfl_time_step;
