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

pub use layer::{Iteration, IterationReport, Node, Scheme, Stage, StageFn};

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
