//! The run directory: resolved scene, frames (VTK, CSV), series, summary,
//! probes.
//! Every file is written atomically (temporary name, then rename), so an
//! interrupted run leaves only complete files; `probes.csv` grows by whole
//! rows, and a resumed run cuts it back to its checkpoint's length.

mod atomic;
mod csv;
pub mod probes;
mod summary;
mod vtk;

pub use atomic::write_atomic;
pub use csv::csv;
pub use summary::{PressureSolves, Summary};
pub use vtk::{pvd, vtp};
