//! Explicit weakly compressible SPH on the device: the passes of
//! `sph_cpu::scheme::wcsph`'s stages.

use super::{GpuScheme, PassNode};
use crate::passes::{NeighbourMode, Pass};
use sph_core::model::Model;

/// The wcsph step for `model`, finding neighbours by `mode`: only the
/// passes its terms need.
#[must_use]
pub fn scheme<const D: usize>(model: &Model<f32, D>, mode: NeighbourMode) -> GpuScheme {
    let initial = super::with_density(super::grid(), mode);
    let mut step = super::with_density(super::reordered_grid(), mode);
    step.push(PassNode::Pass(Pass::Forces));
    step.push(PassNode::Pass(Pass::Control));
    if model.density.continuity.is_some() {
        step.push(PassNode::Pass(Pass::Continuity));
    }
    if model.shifting.is_some() {
        step.push(PassNode::Pass(Pass::Shift));
    }
    step.push(PassNode::Pass(Pass::Integrate));
    step.push(PassNode::Pass(Pass::End));
    GpuScheme {
        name: "wcsph",
        initial,
        step,
    }
}
