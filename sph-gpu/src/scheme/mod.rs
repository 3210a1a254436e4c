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

use crate::passes::{NeighbourMode, Pass};
use sph_core::SolverError;
use sph_core::model::{Model, SchemeKind};

/// The grid every step (and the initial state) starts with: the status
/// words reset, hashing, the scan of the bucket counts, the scatter.
fn grid() -> Vec<PassNode> {
    vec![
        PassNode::Pass(Pass::Begin),
        PassNode::Pass(Pass::Hash),
        PassNode::Scan,
        PassNode::Pass(Pass::Scatter),
    ]
}

/// A step's grid: [`grid`], then the reorder on the steps that reorder.
fn reordered_grid() -> Vec<PassNode> {
    let mut nodes = grid();
    nodes.push(PassNode::OnReorder(vec![Pass::Reorder, Pass::Commit]));
    nodes
}

/// `nodes` followed by the neighbour lists (lists mode) and the density
/// pass (which counts the neighbours on the fly).
fn with_density(mut nodes: Vec<PassNode>, mode: NeighbourMode) -> Vec<PassNode> {
    if mode == NeighbourMode::Lists {
        nodes.push(PassNode::Pass(Pass::Neighbours));
    }
    nodes.push(PassNode::Pass(Pass::Density));
    nodes
}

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
