//! Time-stepping schemes on the device: a step as an ordered list of
//! passes, with an iteration construct recorded as up to `max` pass groups
//! per step whose remaining groups a status word turns into no-ops once
//! converged, with no readback per iteration.
//!
//! [`wcsph`] is the explicit weakly compressible step; [`relaxation`] the
//! test scheme of the iteration construct.

mod layer;
pub mod relaxation;
pub mod wcsph;

pub use layer::{GpuScheme, PassNode};

use crate::passes::NeighbourMode;
use sph_core::SolverError;
use sph_core::model::{Model, SchemeKind};

/// The passes of `model`'s scheme, finding neighbours by `mode`;
/// `Unsupported` for a scheme the device does not run yet (DFSPH).
pub fn for_model<const D: usize>(
    model: &Model<f32, D>,
    mode: NeighbourMode,
) -> Result<GpuScheme, SolverError> {
    match model.scheme {
        SchemeKind::Wcsph => Ok(wcsph::scheme(model, mode)),
        SchemeKind::Relaxation { .. } => Ok(relaxation::scheme(model, mode)),
        SchemeKind::Dfsph(_) => Err(unsupported_dfsph()),
    }
}

/// The error of a DFSPH scene on the GPU backend.
#[must_use]
pub fn unsupported_dfsph() -> SolverError {
    SolverError::Unsupported(
        "DFSPH ([physics.pressure] type = \"dfsph\") does not run on the GPU backend yet: \
         choose the serial or rayon backend (--backend rayon)"
            .into(),
    )
}
