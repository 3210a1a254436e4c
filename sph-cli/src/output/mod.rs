//! The run directory: resolved scene, frames (VTK, CSV), series, summary.
//! Every file is written atomically (temporary name, then rename), so an
//! interrupted run leaves only complete files.

mod atomic;
mod csv;
mod summary;
mod vtk;

pub use atomic::write_atomic;
pub use csv::csv;
pub use summary::{PressureSolves, Summary};
pub use vtk::{pvd, vtp};
