//! Time-stepping schemes: a step as an ordered list of named stages, with
//! an iteration construct for implicit solvers.
//!
//! [`wcsph`] is the explicit weakly compressible step; [`dfsph`] the
//! implicit divergence-free one (Bender & Koschier 2015, 2017);
//! [`relaxation`] is a test scheme for the iteration construct (it moves
//! no particle).

pub mod dfsph;
mod layer;
pub mod relaxation;
pub mod wcsph;
mod work;

pub use layer::{Iteration, IterationReport, Node, Scheme, Stage, StageFn, Work, WorkFn};

use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use sph_core::Real;
use sph_core::model::{Model, SchemeKind};

/// The stages of `model`'s scheme.
pub(crate) fn for_model<T: Real, const D: usize, X: Executor>(
    model: &Model<T, D>,
) -> Scheme<CpuSolver<T, D, X>> {
    match model.scheme {
        SchemeKind::Wcsph => wcsph::scheme(model),
        SchemeKind::Relaxation { .. } => relaxation::scheme(model),
        SchemeKind::Dfsph(_) => dfsph::scheme(model),
    }
}

/// The stages wcsph opens every step with: reorder, neighbours (and wall
/// samples), density (summed, or the continuity equation's carried), and
/// its check before anything moves.
pub(crate) fn summed_density_opening<T: Real, const D: usize, X: Executor>()
-> Vec<Node<CpuSolver<T, D, X>>> {
    opening(Node::counted(
        "density",
        |s| {
            s.density_stage();
            Ok(())
        },
        work::density,
    ))
}

/// The opening with `density` as its density stage (DFSPH's sums the
/// density in its pass over the pairs, with its factors).
pub(crate) fn opening<T: Real, const D: usize, X: Executor>(
    density: Node<CpuSolver<T, D, X>>,
) -> Vec<Node<CpuSolver<T, D, X>>> {
    vec![
        Node::counted("reorder", CpuSolver::reorder_stage, work::reorder),
        Node::counted(
            "neighbours",
            |s| {
                s.neighbour_stage();
                Ok(())
            },
            work::neighbours,
        ),
        density,
        Node::counted(
            "check density",
            CpuSolver::check_density_stage,
            work::check_density,
        ),
    ]
}
