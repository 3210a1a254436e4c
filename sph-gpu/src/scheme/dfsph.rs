//! DFSPH on the device (`SchemeKind::Dfsph`, Bender & Koschier 2015,
//! 2017): the passes of `sph_cpu::scheme::dfsph`'s stages with its relaxed
//! Jacobi solver, both solves iterated groups inside the batch (no
//! readback per iteration: the check pass's done word turns the remaining
//! iterations into no-ops), their errors reduced on the device.
//!
//! Group 0 is the divergence solve, group 1 the density solve. With the
//! continuity density (`physics.density = { type = "continuity", delta = 0
//! }`) the density pass also sums the densities for the divergence
//! solve's test of particles short of neighbours, and a transport pass
//! after the density solve gives the end of the step's density. The
//! Krylov solvers run on the CPU backends only ([`unsupported_krylov`]).

use super::{GpuScheme, PassNode};
use crate::passes::{NeighbourMode, Pass};
use sph_core::SolverError;
use sph_core::model::{Model, SchemeKind};
use sph_core::scene::LinearSolver;

/// Power iterations of the first step's eigenvalue estimate
/// (`sph_cpu::scheme::dfsph`'s `FIRST_POWER_ITERATIONS`); later steps
/// refine the carried vector by one each.
pub const FIRST_POWER_ITERATIONS: u32 = 20;

/// One power iteration of the Jacobi relaxation's estimate.
const POWER: [Pass; 5] = [
    Pass::DfPowerLoad,
    Pass::DfAccelerations,
    Pass::DfPowerDivergence,
    Pass::DfPowerReduce,
    Pass::DfPowerScale,
];

/// The DFSPH step for `model`, finding neighbours by `mode`; `Unsupported`
/// for a Krylov linear solver.
pub fn scheme<const D: usize>(
    model: &Model<f32, D>,
    mode: NeighbourMode,
) -> Result<GpuScheme, SolverError> {
    let SchemeKind::Dfsph(cfg) = model.scheme else {
        return Err(SolverError::Unsupported(
            "the dfsph passes of a scene whose scheme is not DFSPH".into(),
        ));
    };
    if cfg.linear_solver != LinearSolver::Jacobi {
        return Err(unsupported_krylov(cfg.linear_solver));
    }
    let max = cfg.max_iterations.max(1);
    let initial = super::with_density(super::grid(), mode);
    let mut step = super::with_density(super::reordered_grid(), mode);
    let centred = model.dfsph_source_centred();
    let solve = |group: u32, source: Pass| {
        let mut nodes = vec![PassNode::Pass(source)];
        // The source's mass-weighted mean removed (the pressure's level is
        // free: `Model::dfsph_source_centred`).
        if centred {
            nodes.push(PassNode::Pass(Pass::DfSourceMean));
            nodes.push(PassNode::Pass(Pass::DfSourceCentre));
        }
        nodes.extend([
            PassNode::Pass(Pass::DfAccelerations),
            PassNode::Pass(Pass::DfResidual),
            PassNode::Pass(Pass::DfStart(group)),
            PassNode::Pass(Pass::DfStartCommit),
            PassNode::Iterate {
                group,
                body: vec![
                    Pass::DfGuard,
                    Pass::DfJacobi,
                    Pass::DfAccelerations,
                    Pass::DfResidual,
                ],
                max,
            },
            PassNode::Pass(Pass::DfRestore),
        ]);
        nodes
    };
    let mut first = vec![Pass::DfPowerInit];
    for _ in 1..FIRST_POWER_ITERATIONS {
        first.extend(POWER);
    }
    step.extend([
        PassNode::Pass(Pass::DfFactors),
        PassNode::Pass(Pass::Forces),
        PassNode::Pass(Pass::Control),
    ]);
    // The shifts of the step's start, before the density solve reads them
    // (summed density); the integration adds them and their corrections.
    if model.shifting.is_some() {
        step.push(PassNode::Pass(Pass::Shift));
    }
    step.push(PassNode::FirstStep(first));
    step.extend(POWER.map(PassNode::Pass));
    step.extend(solve(0, Pass::DfDivergenceSource));
    step.push(PassNode::Pass(Pass::DfDivergenceFinish));
    step.extend(solve(1, Pass::DfDensitySource));
    step.push(PassNode::Pass(Pass::DfDensityFinish));
    if model.density.continuity.is_some() {
        step.push(PassNode::Pass(Pass::DfTransported));
    }
    step.extend([PassNode::Pass(Pass::Integrate), PassNode::Pass(Pass::End)]);
    Ok(GpuScheme {
        name: "dfsph",
        initial,
        step,
    })
}

/// The error of a DFSPH scene whose linear solver is a Krylov solver, on
/// the GPU backend.
#[must_use]
pub fn unsupported_krylov(solver: LinearSolver) -> SolverError {
    SolverError::Unsupported(format!(
        "linear_solver = \"{}\" runs on the CPU backends only (faer's Krylov solvers): on the \
         GPU backend set [physics.pressure] linear_solver = \"jacobi\", or choose --backend rayon",
        solver.name()
    ))
}
