//! The passes a scheme records, each a `.wgsl` file under
//! `sph-gpu/shaders/`, and the buffers their binding numbers stand for.
//!
//! Every buffer has one binding number for all passes ([`Buf::binding`]);
//! a pass declares the buffers it uses at those numbers (read-only or
//! read-write as it needs them), and the bind-group layout is read from
//! the composed shader itself ([`bindings_of`](crate::shaders::bindings_of)),
//! so the host never restates a shader's bindings.

/// How the GPU finds neighbours.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NeighbourMode {
    /// Per-step lists of capacity `cap` (grown on overflow); the density,
    /// force and continuity passes read them.
    #[default]
    Lists,
    /// Every pass walks the 3^D cells itself.
    OnTheFly,
}

/// A pass: one compute shader file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pass {
    /// Per-step status words reset (one thread).
    Begin,
    /// Cell bucket of each particle, `atomicAdd` counts.
    Hash,
    /// Particles into bucket order.
    Scatter,
    /// State permuted into bucket order (memory locality).
    Reorder,
    /// The permuted state copied back, the bucket order made the identity.
    Commit,
    /// Neighbour lists (lists mode).
    Neighbours,
    /// Neighbour statistics on the fly (schemes that do not count).
    Count,
    /// Density and pressure.
    Density,
    /// Accelerations.
    Forces,
    /// Overflow and failure checks, the step's dt (one thread).
    Control,
    /// The continuity equation's density at the end of the step.
    Continuity,
    /// Particle shifting: each particle's shift and the corrections of its
    /// velocity and density.
    Shift,
    /// Symplectic Euler, guard, stability check.
    Integrate,
    /// Books the step in the status words (one thread).
    End,
    /// Opens an iterated group (one thread).
    IterationBegin,
    /// Closes one iteration of group `k`: convergence test (one thread).
    IterationCheck(u32),
    /// Ends an iterated group (one thread).
    IterationEnd,
    /// Relaxation test scheme: weighted density and residual.
    WeightedDensity,
    /// Relaxation test scheme: Richardson's update of the weights.
    UpdateWeights,
    /// Relaxation test scheme: pressures and speeds of the relaxed state.
    RelaxationCommit,
    /// DFSPH: the factors `A_ii / dt^2` and the walls' `rho0 grad Gamma`.
    DfFactors,
    /// DFSPH, first step: the power iteration's start vector from the ids.
    DfPowerInit,
    /// DFSPH: the power iteration's vector into the stiffnesses.
    DfPowerLoad,
    /// DFSPH: `y = -diag^-1 D ap` and its workgroup norms.
    DfPowerDivergence,
    /// DFSPH: the norms summed, the eigenvalue and the relaxation (one
    /// workgroup).
    DfPowerReduce,
    /// DFSPH: the power iteration's vector normalised.
    DfPowerScale,
    /// DFSPH: the divergence solve's source and warm start.
    DfDivergenceSource,
    /// DFSPH: the density solve's source and warm start.
    DfDensitySource,
    /// DFSPH with a centred source: its mass-weighted mean (one workgroup).
    DfSourceMean,
    /// DFSPH with a centred source: the mean removed, the cold error.
    DfSourceCentre,
    /// DFSPH: the pressure accelerations `-(G kappa)`.
    DfAccelerations,
    /// DFSPH: the residual `b - A kappa` and the solve's error.
    DfResidual,
    /// DFSPH: warm or cold start of solve `k` (one thread).
    DfStart(u32),
    /// DFSPH: a cold start's zero stiffnesses.
    DfStartCommit,
    /// DFSPH: the latest check's guard action (the iterate kept as the
    /// best, or the solve restarted from it).
    DfGuard,
    /// DFSPH: the best iterate restored where the solve ended elsewhere.
    DfRestore,
    /// DFSPH: the relaxed, projected Jacobi update.
    DfJacobi,
    /// DFSPH: the divergence-free velocities, then the non-pressure
    /// forces' prediction.
    DfDivergenceFinish,
    /// DFSPH: the corrected velocities and the reported pressures.
    DfDensityFinish,
    /// DFSPH with the continuity density: the density transported to the
    /// end of the step by the corrected velocities.
    DfTransported,
}

impl Pass {
    /// The shader file under `sph-gpu/shaders/` and its text.
    #[must_use]
    pub fn source(self) -> (&'static str, &'static str) {
        macro_rules! file {
            ($p:literal) => {
                ($p, include_str!(concat!("../shaders/", $p)))
            };
        }
        match self {
            Pass::Begin => file!("grid/begin.wgsl"),
            Pass::Hash => file!("grid/hash.wgsl"),
            Pass::Scatter => file!("grid/scatter.wgsl"),
            Pass::Reorder => file!("grid/reorder.wgsl"),
            Pass::Commit => file!("grid/commit.wgsl"),
            Pass::Neighbours => file!("grid/neighbours.wgsl"),
            Pass::Count => file!("grid/count.wgsl"),
            Pass::Density => file!("wcsph/density.wgsl"),
            Pass::Forces => file!("wcsph/forces.wgsl"),
            Pass::Control => file!("wcsph/control.wgsl"),
            Pass::Continuity => file!("wcsph/continuity.wgsl"),
            Pass::Shift => file!("wcsph/shift.wgsl"),
            Pass::Integrate => file!("wcsph/integrate.wgsl"),
            Pass::End => file!("grid/end.wgsl"),
            Pass::IterationBegin => file!("iteration/begin.wgsl"),
            Pass::IterationCheck(_) => file!("iteration/check.wgsl"),
            Pass::IterationEnd => file!("iteration/end.wgsl"),
            Pass::WeightedDensity => file!("relaxation/weighted_density.wgsl"),
            Pass::UpdateWeights => file!("relaxation/update_weights.wgsl"),
            Pass::RelaxationCommit => file!("relaxation/commit.wgsl"),
            Pass::DfFactors => file!("dfsph/factors.wgsl"),
            Pass::DfPowerInit => file!("dfsph/power_init.wgsl"),
            Pass::DfPowerLoad => file!("dfsph/power_load.wgsl"),
            Pass::DfPowerDivergence => file!("dfsph/power_divergence.wgsl"),
            Pass::DfPowerReduce => file!("dfsph/power_reduce.wgsl"),
            Pass::DfPowerScale => file!("dfsph/power_scale.wgsl"),
            Pass::DfDivergenceSource => file!("dfsph/divergence_source.wgsl"),
            Pass::DfDensitySource => file!("dfsph/density_source.wgsl"),
            Pass::DfSourceMean => file!("dfsph/source_mean.wgsl"),
            Pass::DfSourceCentre => file!("dfsph/source_centre.wgsl"),
            Pass::DfAccelerations => file!("dfsph/accelerations.wgsl"),
            Pass::DfResidual => file!("dfsph/residual.wgsl"),
            Pass::DfStart(_) => file!("dfsph/start.wgsl"),
            Pass::DfStartCommit => file!("dfsph/start_commit.wgsl"),
            Pass::DfGuard => file!("dfsph/guard.wgsl"),
            Pass::DfRestore => file!("dfsph/restore.wgsl"),
            Pass::DfJacobi => file!("dfsph/jacobi.wgsl"),
            Pass::DfDivergenceFinish => file!("dfsph/divergence_finish.wgsl"),
            Pass::DfDensityFinish => file!("dfsph/density_finish.wgsl"),
            Pass::DfTransported => file!("dfsph/transported.wgsl"),
        }
    }

    /// Whether the pass runs as one thread.
    #[must_use]
    pub fn single(self) -> bool {
        matches!(
            self,
            Pass::Begin
                | Pass::Control
                | Pass::End
                | Pass::IterationBegin
                | Pass::IterationCheck(_)
                | Pass::IterationEnd
                | Pass::DfPowerReduce
                | Pass::DfSourceMean
                | Pass::DfStart(_)
        )
    }

    /// The label of the pass (its file's name).
    #[must_use]
    pub fn name(self) -> &'static str {
        self.source().0
    }
}

/// Which of the ping-pong pair of positions and velocities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The current state.
    Cur,
    /// The other buffer (integration output, reorder scratch).
    Next,
}

/// A buffer of the solver, by the binding number every pass gives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Buf {
    /// `Params` uniform.
    Params,
    /// Status words.
    Status,
    /// Density-map table.
    Table,
    /// Positions (vec4 per particle).
    Pos(Side),
    /// Velocities (vec4 per particle; w carries the continuity density).
    Vel(Side),
    /// Masses.
    Mass,
    /// Masses in bucket order (reorder scratch).
    MassTmp,
    /// Original particle id of each slot.
    Ids,
    /// Ids in bucket order (reorder scratch).
    IdsTmp,
    /// Densities.
    Rho,
    /// Continuity density at the end of the step (DFSPH's transported
    /// density: until its transport pass, the summed densities that the
    /// divergence solve tests for particles short of neighbours).
    RhoNext,
    /// Pressures.
    Prs,
    /// Accelerations (vec4).
    Acc,
    /// Bucket of each particle.
    Bucket,
    /// Bucket counts, then (after the scan) offsets.
    Counts,
    /// Scatter cursors.
    Cursor,
    /// Particles in bucket order.
    Sorted,
    /// Neighbours per particle (the true count, even past capacity).
    NbrCount,
    /// Neighbour lists, entry `k` of particle `i` at `k * n + i`.
    NbrList,
    /// The fields the scheme carries from step to step, field-major
    /// (field `f` of particle `i` at `f n + i`).
    Carried,
    /// The carried field in bucket order (reorder scratch).
    CarriedTmp,
    /// DFSPH: `A_ii / dt^2` per particle.
    DfDiag,
    /// DFSPH: the solve's source `b`.
    DfSource,
    /// DFSPH: the stiffnesses `kappa`.
    DfKappa,
    /// DFSPH: the residual `b - A kappa`.
    DfResidual,
    /// DFSPH: the pressure accelerations `-(G kappa)` (vec4).
    DfAp,
    /// DFSPH: the walls' `rho0 grad Gamma` (vec4; zero away from them).
    DfWallGrad,
    /// Per-workgroup partial sums (vec2 per workgroup).
    Partials,
    /// DFSPH: the stiffnesses before the latest Jacobi sweep (the
    /// Chebyshev semi-iteration's previous iterate).
    DfPrev,
    /// Particle shifting: two vec4 per particle, the shift (w: the
    /// density's correction) at `2 i` and the velocity's correction at `2 i
    /// + 1`.
    Shift,
    /// DFSPH: the solve's best iterate's stiffness and residual (vec2 per
    /// particle; `dfsph::guard`).
    DfBestKr,
    /// DFSPH: the best iterate's pressure accelerations (vec4).
    DfBestAp,
}

impl Buf {
    /// Every buffer, in binding order.
    pub const ALL: [Buf; 34] = [
        Buf::Params,
        Buf::Status,
        Buf::Table,
        Buf::Pos(Side::Cur),
        Buf::Pos(Side::Next),
        Buf::Vel(Side::Cur),
        Buf::Vel(Side::Next),
        Buf::Mass,
        Buf::MassTmp,
        Buf::Ids,
        Buf::IdsTmp,
        Buf::Rho,
        Buf::RhoNext,
        Buf::Prs,
        Buf::Acc,
        Buf::Bucket,
        Buf::Counts,
        Buf::Cursor,
        Buf::Sorted,
        Buf::NbrCount,
        Buf::NbrList,
        Buf::Carried,
        Buf::CarriedTmp,
        Buf::DfDiag,
        Buf::DfSource,
        Buf::DfKappa,
        Buf::DfResidual,
        Buf::DfAp,
        Buf::DfWallGrad,
        Buf::Partials,
        Buf::DfPrev,
        Buf::Shift,
        Buf::DfBestKr,
        Buf::DfBestAp,
    ];

    /// The binding number every pass declares this buffer at.
    #[must_use]
    pub fn binding(self) -> u32 {
        Self::ALL
            .iter()
            .position(|&b| b == self)
            .map_or(u32::MAX, |k| k as u32)
    }

    /// The buffer bound at `binding`.
    #[must_use]
    pub fn at(binding: u32) -> Option<Buf> {
        Self::ALL.get(binding as usize).copied()
    }
}
