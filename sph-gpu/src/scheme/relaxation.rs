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
    let grid = || {
        vec![
            PassNode::Pass(Pass::Begin),
            PassNode::Pass(Pass::Hash),
            PassNode::Scan,
            PassNode::Pass(Pass::Scatter),
        ]
    };
    let neighbours = match mode {
        NeighbourMode::Lists => Pass::Neighbours,
        NeighbourMode::OnTheFly => Pass::Count,
    };
    // The initial state as wcsph's: summed densities and their pressures
    // (the density pass counts the neighbours when there are no lists).
    let mut initial = grid();
    if mode == NeighbourMode::Lists {
        initial.push(PassNode::Pass(Pass::Neighbours));
    }
    initial.push(PassNode::Pass(Pass::Density));
    let mut step = grid();
    step.push(PassNode::OnReorder(vec![Pass::Reorder, Pass::Commit]));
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
