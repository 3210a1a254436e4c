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
use sph_core::model::{Model, SchemeKind};

/// The passes of `model`'s scheme, finding neighbours by `mode`.
#[must_use]
pub fn for_model<const D: usize>(model: &Model<f32, D>, mode: NeighbourMode) -> GpuScheme {
    match model.scheme {
        SchemeKind::Wcsph => wcsph::scheme(model, mode),
        SchemeKind::Relaxation { .. } => relaxation::scheme(model, mode),
    }
}
