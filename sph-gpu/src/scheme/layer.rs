//! The scheme layer on the device: pass lists and iterated groups.

use crate::passes::Pass;

/// One entry of a step.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PassNode {
    /// A pass, every step.
    Pass(Pass),
    /// The exclusive scan of the bucket counts into offsets.
    Scan,
    /// Passes recorded only on the steps that reorder the particles.
    OnReorder(Vec<Pass>),
    /// Passes recorded only on the solver's first step (DFSPH's first
    /// eigenvalue estimate).
    FirstStep(Vec<Pass>),
    /// An iterated group: recorded as `begin`, then up to `max` times the
    /// body and the check of group `group` (which sets the done word at
    /// the tolerance or the maximum), then `end`. Fewer may be recorded:
    /// a group that needs more halts the batch at `end`, and the step goes
    /// on in another submission from the group, its count kept.
    Iterate {
        /// The group's index into the parameters' tolerances and maxima.
        group: u32,
        /// Its passes, in order.
        body: Vec<Pass>,
        /// The most iterations (the groups recorded per step).
        max: u32,
    },
}

/// A scheme: the passes of its initial state (grid and densities) and of
/// one step.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GpuScheme {
    /// The scheme's name (`"wcsph"`).
    pub name: &'static str,
    /// What runs once at construction, so that the first snapshot has
    /// densities (and the lists their size).
    pub initial: Vec<PassNode>,
    /// One step.
    pub step: Vec<PassNode>,
}

impl GpuScheme {
    /// Every distinct pass the scheme records, for compiling pipelines.
    #[must_use]
    pub fn passes(&self) -> Vec<Pass> {
        let mut out: Vec<Pass> = Vec::new();
        let mut add = |p: Pass| {
            if !out.contains(&p) {
                out.push(p);
            }
        };
        for node in self.initial.iter().chain(&self.step) {
            match node {
                PassNode::Pass(p) => add(*p),
                PassNode::Scan => {}
                PassNode::OnReorder(ps) | PassNode::FirstStep(ps) => {
                    ps.iter().for_each(|&p| add(p));
                }
                PassNode::Iterate { group, body, .. } => {
                    add(Pass::IterationBegin);
                    body.iter().for_each(|&p| add(p));
                    add(Pass::IterationCheck(*group));
                    add(Pass::IterationEnd);
                }
            }
        }
        out
    }

    /// Dispatches one step records (scan levels counted as one) when
    /// group `g` with most iterations `max` is recorded `recorded(g, max)`
    /// times, for sizing batches.
    #[must_use]
    pub fn dispatches_per_step(&self, recorded: impl Fn(u32, u32) -> u32) -> usize {
        self.step
            .iter()
            .map(|node| match node {
                PassNode::Pass(_) | PassNode::Scan => 1,
                PassNode::OnReorder(ps) => ps.len(),
                PassNode::FirstStep(_) => 0,
                PassNode::Iterate { group, body, max } => {
                    2 + recorded(*group, *max) as usize * (body.len() + 1)
                }
            })
            .sum()
    }

    /// The names of a step's passes in order, an iterated group as
    /// `iterate[body, ...] x max`.
    #[must_use]
    pub fn outline(&self) -> Vec<String> {
        self.step
            .iter()
            .map(|node| match node {
                PassNode::Pass(p) => p.name().to_owned(),
                PassNode::Scan => "scan".to_owned(),
                PassNode::OnReorder(ps) => format!(
                    "on reorder[{}]",
                    ps.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ")
                ),
                PassNode::FirstStep(ps) => format!("first step[{} passes]", ps.len()),
                PassNode::Iterate { body, max, .. } => format!(
                    "iterate[{}] x {max}",
                    body.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ")
                ),
            })
            .collect()
    }
}
