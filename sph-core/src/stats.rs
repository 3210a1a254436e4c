//! What a step measured.

/// Neighbour counts over all particles (a particle counts itself).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NeighbourStats {
    /// Fewest neighbours of any particle.
    pub min: u32,
    /// Mean over particles.
    pub mean: f64,
    /// Most neighbours of any particle.
    pub max: u32,
}

/// Statistics of the latest step, and totals since the start.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Steps taken.
    pub step: u64,
    /// Simulated time after the step.
    pub time: f64,
    /// dt of the latest step.
    pub dt: f64,
    /// Smallest dt used so far.
    pub dt_min: f64,
    /// Largest dt used so far.
    pub dt_max: f64,
    /// Neighbour counts of the latest step.
    pub neighbours: NeighbourStats,
    /// Largest particle speed after the step.
    pub max_speed: f64,
    /// Largest `|rho - rho0| / rho0` over particles in the latest step.
    pub max_density_error: f64,
    /// Mean `|rho - rho0| / rho0` over particles in the latest step.
    pub mean_density_error: f64,
    /// How often the non-penetration guard acted, in total.
    pub guard_activations: u64,
    /// Particles with `phi < 0` (inside the solid) after the step.
    pub particles_outside: u64,
    /// Iterations the scheme's iterated groups took in the latest step (0
    /// for explicit schemes).
    pub iterations: u32,
    /// DFSPH's divergence solve in the latest step (all zero for other
    /// schemes).
    pub divergence_solve: SolveStats,
    /// DFSPH's density (constant-density) solve in the latest step.
    pub density_solve: SolveStats,
    /// Pressure solves that stopped at their iteration limit short of
    /// their tolerance, in total.
    pub unconverged_solves: u64,
    /// Pressure-solve iterations, in total.
    pub solve_iterations: u64,
}

/// How one pressure solve of a step ended.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// The linear solver's iterations (Jacobi sweeps, or Krylov
    /// iterations summed over the active-set passes).
    pub iterations: u32,
    /// The error reached: the mean relative compression the step leaves
    /// (density solve) or causes per step (divergence solve).
    pub error: f64,
    /// Whether the error reached the solve's tolerance.
    pub converged: bool,
}
