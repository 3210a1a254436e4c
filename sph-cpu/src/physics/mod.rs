//! Per-particle physics, written once as pure functions over a neighbour
//! slice. Executors only decide which particles a thread handles.

mod cfl;
mod density;
mod forces;

pub use forces::State;

pub use cfl::cfl_time_step;
pub use density::density;
pub use forces::acceleration;
