//! `summary.json`.

use serde::Serialize;

/// The keys of DESIGN section 8, plus how the run ended.
#[derive(Debug, Default, Serialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// `serial`, `rayon` or `gpu`.
    pub backend: String,
    /// `f32` or `f64`.
    pub precision: String,
    /// 2 or 3.
    pub dim: usize,
    /// Number of particles.
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached.
    pub sim_time: f64,
    /// Wall time spent stepping the solver (output excluded), over every
    /// part of a resumed run.
    pub wall_s: f64,
    /// `particles * steps / wall_s` (the steps this run's solvers took).
    pub particle_steps_per_s: f64,
    /// Threads used.
    pub threads: usize,
    /// Smallest dt used.
    pub dt_min: f64,
    /// Largest dt used.
    pub dt_max: f64,
    /// Largest `|rho - rho0| / rho0` at the last step.
    pub max_density_error: f64,
    /// Particles inside the solid at the end.
    pub particles_outside: u64,
    /// How often the non-penetration guard acted.
    pub guard_activations: u64,
    /// DFSPH's pressure solves (absent for other schemes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure_solves: Option<PressureSolves>,
    /// Frames written.
    pub frames: usize,
    /// `completed`, `interrupted` or `failed`.
    pub status: String,
    /// Whether the run was interrupted by a signal.
    pub interrupted: bool,
    /// The signal that interrupted it: `SIGINT`, `SIGTERM` or `SIGHUP`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub signal: Option<String>,
    /// The error of a failed run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// What the run did that makes its results doubtful, with advice (for
    /// example a guard that acted on more than 10 % of particle-steps).
    pub warnings: Vec<String>,
    /// The step of the latest checkpoint (`checkpoint.sph`) this run wrote.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoint_step: Option<u64>,
    /// The steps at which the run was resumed (`sph run --resume`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub resumed_at: Vec<u64>,
    /// Wall time of this invocation, output included.
    pub total_wall_s: f64,
}

/// How DFSPH's pressure solves went over the run.
#[derive(Debug, Default, Serialize)]
pub struct PressureSolves {
    /// The linear solver (`jacobi`, `bicgstab`, `conjugate-gradient`).
    pub linear_solver: String,
    /// Iterations of both solves, in total.
    pub iterations: u64,
    /// Their mean per step.
    pub iterations_per_step: f64,
    /// Solves that stopped at `max_iterations` short of their tolerance.
    pub unconverged: u64,
    /// The last step's divergence solve: iterations and error reached.
    pub last_divergence: (u32, f64),
    /// The last step's density solve: iterations and error reached.
    pub last_density: (u32, f64),
}
