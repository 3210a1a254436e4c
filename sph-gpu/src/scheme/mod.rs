//! Time-stepping schemes on the device: a step as an ordered list of
//! passes, with an iteration construct recorded as up to `max` pass groups
//! per step whose remaining groups a status word turns into no-ops once
//! converged, with no readback per iteration.
//!
//! [`wcsph`] is the explicit weakly compressible step; [`dfsph`] the
//! implicit pressure solver; [`relaxation`] the test scheme of the
//! iteration construct.

pub mod dfsph;
mod layer;
pub mod relaxation;
pub mod wcsph;

pub use layer::{GpuScheme, PassNode};

use crate::passes::NeighbourMode;
use sph_core::SolverError;
use sph_core::model::{Model, SchemeKind};

/// The passes of `model`'s scheme, finding neighbours by `mode`;
/// `Unsupported` for what the device does not run (DFSPH with a Krylov
/// solver).
pub fn for_model<const D: usize>(
    model: &Model<f32, D>,
    mode: NeighbourMode,
) -> Result<GpuScheme, SolverError> {
    match model.scheme {
        SchemeKind::Wcsph => Ok(wcsph::scheme(model, mode)),
        SchemeKind::Relaxation { .. } => Ok(relaxation::scheme(model, mode)),
        SchemeKind::Dfsph(_) => dfsph::scheme(model, mode),
    }
}
