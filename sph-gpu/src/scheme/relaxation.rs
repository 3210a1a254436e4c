//! The relaxation test scheme on the device (`SchemeKind::Relaxation`):
//! the passes of `sph_cpu::scheme::relaxation`'s stages, its iteration an
//! iterated group.

use super::{GpuScheme, PassNode};
use crate::passes::{NeighbourMode, Pass};
use sph_core::model::{Model, SchemeKind};

/// The relaxation step for `model`, finding neighbours by `mode`.
#[must_use]
pub fn scheme<const D: usize>(model: &Model<f32, D>, mode: NeighbourMode) -> GpuScheme {
    let max = match model.scheme {
        SchemeKind::Relaxation { max_iterations, .. } => max_iterations.max(1),
        SchemeKind::Wcsph | SchemeKind::Dfsph(_) => 1,
    };
    let neighbours = match mode {
        NeighbourMode::Lists => Pass::Neighbours,
        NeighbourMode::OnTheFly => Pass::Count,
    };
    // The initial state as wcsph's: summed densities and their pressures
    // (the density pass counts the neighbours when there are no lists).
    let initial = super::with_density(super::grid(), mode);
    let mut step = super::reordered_grid();
    step.extend([
        PassNode::Pass(neighbours),
        PassNode::Pass(Pass::WeightedDensity),
        PassNode::Iterate {
            group: 0,
            body: vec![Pass::UpdateWeights, Pass::WeightedDensity],
            max,
        },
        PassNode::Pass(Pass::Control),
        PassNode::Pass(Pass::RelaxationCommit),
        PassNode::Pass(Pass::End),
    ]);
    GpuScheme {
        name: "relaxation",
        initial,
        step,
    }
}
