//! The status buffer: the words the step's shaders write, shared by the
//! host and the WGSL (`shaders/common/status.wgsl`, compared by a test), so
//! that a batch of steps runs with one readback at its end.
//!
//! Per-step words are reset by the `begin` pass of each step; batch words
//! persist across the steps of one submission. Once `HALT` is non-zero every
//! later pass of the batch does nothing, so the state of the last completed
//! step stays in its buffers.

/// Guard activations, summed over the batch.
pub const GUARD: usize = 0;
/// Per step: smallest `particle * 4 + code` of a failing particle
/// (code 0 a pressure solve's non-finite residual, 1 position, 2
/// velocity, 3 density), or [`NO_FAILURE`].
pub const FAIL: usize = 1;
/// Per step: largest speed after integration (f32 bits).
pub const MAX_SPEED: usize = 2;
/// Per step: largest |rho - rho0| / rho0 (f32 bits).
pub const MAX_DENSITY_ERR: usize = 3;
/// Per step: most neighbours of one particle (itself included).
pub const NBR_MAX: usize = 4;
/// Per step: fewest neighbours of one particle.
pub const NBR_MIN: usize = 5;
/// Per step: total neighbour count, low and high words.
pub const NBR_SUM: usize = 6;
/// Per step: largest |a| (f32 bits).
pub const MAX_ACC: usize = 8;
/// Batch: why the batch stopped early (`HALT_*`), 0 while running.
pub const HALT: usize = 9;
/// Batch: steps completed.
pub const STEPS: usize = 10;
/// Per step: this step's dt (f32 bits).
pub const DT: usize = 11;
/// Batch: simulated time left before the batch must stop (f32 bits; +inf
/// without a limit).
pub const REMAINING: usize = 12;
/// Per step: the previous step's largest speed (f32 bits), for CFL.
pub const PREV_SPEED: usize = 13;
/// Per step: sum of |rho - rho0| / rho0 in units of 2^-20 (each particle
/// clamped to 1), low and high words.
pub const DERR_SUM: usize = 14;
/// Per step: 1 when this step was shortened to land on the time limit.
pub const LANDED: usize = 16;
/// The dt that fell below `dt_min` (f32 bits), with [`HALT_DT`].
pub const FAILED_DT: usize = 17;
/// Batch: simulated time left in the damping phase (f32 bits; <= 0 when
/// over or without damping).
pub const DAMP_LEFT: usize = 18;
/// Per step: particles inside the solid after the step.
pub const OUTSIDE: usize = 19;
/// Iterations of the iterated group under way.
pub const ITER_COUNT: usize = 20;
/// 1 once the iterated group under way has converged or reached its most
/// iterations: its remaining passes do nothing.
pub const ITER_DONE: usize = 21;
/// The iterated group's residual sum (units of 2^-20), low and high words.
pub const ITER_RESIDUAL: usize = 22;
/// Per step: iterations of every iterated group.
pub const ITERATIONS: usize = 24;
/// The last iteration's residual (f32 bits).
pub const ITER_LAST: usize = 25;
/// DFSPH, per step: the iterations of solve `k` (divergence 0, density 1)
/// at word `DF_ITERS + k`.
pub const DF_ITERS: usize = 26;
/// DFSPH, per step: the error solve `k` reached (f32 bits), at word
/// `DF_ERROR + k`.
pub const DF_ERROR: usize = 28;
/// DFSPH, per step: the Jacobi relaxation omega (f32 bits).
pub const DF_OMEGA: usize = 30;
/// DFSPH, per step: the power iteration's latest eigenvalue estimate (f32
/// bits; 0 before one).
pub const DF_LAMBDA: usize = 31;
/// DFSPH, per step: 1 once the power iteration met a zero or non-finite
/// norm (its remaining iterations do nothing, as the CPU's loop breaks).
pub const DF_SKIP: usize = 32;
/// DFSPH: the latest power iteration's `|y|` (f32 bits).
pub const DF_NORM: usize = 33;
/// DFSPH: the solve's error with zero stiffnesses (fixed point, units of
/// 2^-20, low and high words).
pub const DF_COLD: usize = 34;
/// DFSPH: 1 when a carried stiffness of the solve under way is non-zero.
pub const DF_ANY: usize = 36;
/// DFSPH: 1 when the solve under way started warm.
pub const DF_WARM: usize = 37;
/// DFSPH: the solve's error after its previous iteration (f32 bits).
pub const DF_PREVIOUS: usize = 38;
/// DFSPH: iterations in a row that raised the solve's error.
pub const DF_RISES: usize = 39;
/// Batch: iterations of every iterated group, low and high words.
pub const BATCH_ITERATIONS: usize = 40;
/// Batch: DFSPH solves that stopped at their most iterations short of
/// their tolerance.
pub const BATCH_UNCONVERGED: usize = 42;
/// The iterated group under way (its last check's).
pub const ITER_GROUP: usize = 43;
/// Batch: the most iterations group `k` took in one step, at word
/// `GROUP_MOST + k` (four groups).
pub const GROUP_MOST: usize = 44;
/// Per step: the largest density-diffusion stiffness (f32 bits), for the
/// CFL step's limit ([`sph_core::diffusion_time_step`]).
pub const MAX_DIFFUSION: usize = 48;
/// DFSPH, with a centred source (`Model::dfsph_source_centred`): the
/// solve's source's mass-weighted mean (f32 bits).
pub const DF_MEAN: usize = 49;
/// DFSPH: the solve's lowest error yet (f32 bits; `dfsph::guard`).
pub const DF_BEST: usize = 50;
/// DFSPH: what the latest check asks of the next guard pass: nothing,
/// [`GUARD_KEEP`] or [`GUARD_RESTART`].
pub const DF_ACTION: usize = 51;
/// DFSPH: the iteration the Chebyshev recurrence counts from (the solve's
/// start, or its latest restart).
pub const DF_CHEBYSHEV_FROM: usize = 52;
/// DFSPH: 1 where the solve just done ended short of its tolerance on an
/// iterate worse than its best (the restore pass restores the best).
pub const DF_RESTORE: usize = 53;
/// Words before the dt log.
pub const WORDS: usize = 54;
/// Most steps in one batch; the dt of completed step `k` is word
/// `WORDS + k`.
pub const MAX_BATCH: usize = 64;
/// Words in the status buffer.
pub const LEN: usize = WORDS + MAX_BATCH;

/// [`DF_ACTION`]: the iterate is the solve's best, to be kept.
pub const GUARD_KEEP: u32 = 1;
/// [`DF_ACTION`]: the solve restarts from its best.
pub const GUARD_RESTART: u32 = 2;

/// [`FAIL`] when no particle failed.
pub const NO_FAILURE: u32 = u32::MAX;
/// A particle's state failed the stability check.
pub const HALT_FAILED: u32 = 1;
/// The CFL step fell below `dt_min`.
pub const HALT_DT: u32 = 2;
/// A neighbour list overflowed its capacity (grow and redo the step).
pub const HALT_OVERFLOW: u32 = 3;
/// The step landed on the time limit.
pub const HALT_LANDED: u32 = 4;
/// An iterated group ran out of recorded iterations short of its
/// tolerance and its most iterations: the step goes on in another
/// submission from the group ([`ITER_GROUP`]).
pub const HALT_CONTINUE: u32 = 5;

/// Fixed-point scale of [`DERR_SUM`].
pub const DERR_SCALE: f64 = (1u64 << 20) as f64;

/// The word indices and codes above by the names `shaders/common/status.wgsl`
/// gives them, for the test that compares the two.
#[must_use]
pub fn named() -> Vec<(&'static str, u64)> {
    vec![
        ("S_GUARD", GUARD as u64),
        ("S_FAIL", FAIL as u64),
        ("S_MAX_SPEED", MAX_SPEED as u64),
        ("S_MAX_DERR", MAX_DENSITY_ERR as u64),
        ("S_NBR_MAX", NBR_MAX as u64),
        ("S_NBR_MIN", NBR_MIN as u64),
        ("S_NBR_SUM", NBR_SUM as u64),
        ("S_MAX_ACC", MAX_ACC as u64),
        ("S_HALT", HALT as u64),
        ("S_STEPS", STEPS as u64),
        ("S_DT", DT as u64),
        ("S_REMAINING", REMAINING as u64),
        ("S_PREV_SPEED", PREV_SPEED as u64),
        ("S_DERR_SUM", DERR_SUM as u64),
        ("S_LANDED", LANDED as u64),
        ("S_FAILED_DT", FAILED_DT as u64),
        ("S_DAMP_LEFT", DAMP_LEFT as u64),
        ("S_OUTSIDE", OUTSIDE as u64),
        ("S_ITER_COUNT", ITER_COUNT as u64),
        ("S_ITER_DONE", ITER_DONE as u64),
        ("S_ITER_RESIDUAL", ITER_RESIDUAL as u64),
        ("S_ITERATIONS", ITERATIONS as u64),
        ("S_ITER_LAST", ITER_LAST as u64),
        ("S_DF_ITERS", DF_ITERS as u64),
        ("S_DF_ERROR", DF_ERROR as u64),
        ("S_DF_OMEGA", DF_OMEGA as u64),
        ("S_DF_LAMBDA", DF_LAMBDA as u64),
        ("S_DF_SKIP", DF_SKIP as u64),
        ("S_DF_NORM", DF_NORM as u64),
        ("S_DF_COLD", DF_COLD as u64),
        ("S_DF_ANY", DF_ANY as u64),
        ("S_DF_WARM", DF_WARM as u64),
        ("S_DF_PREVIOUS", DF_PREVIOUS as u64),
        ("S_DF_RISES", DF_RISES as u64),
        ("S_BATCH_ITERATIONS", BATCH_ITERATIONS as u64),
        ("S_BATCH_UNCONVERGED", BATCH_UNCONVERGED as u64),
        ("S_ITER_GROUP", ITER_GROUP as u64),
        ("S_GROUP_MOST", GROUP_MOST as u64),
        ("S_MAX_DIFFUSION", MAX_DIFFUSION as u64),
        ("S_DF_MEAN", DF_MEAN as u64),
        ("S_DF_BEST", DF_BEST as u64),
        ("S_DF_ACTION", DF_ACTION as u64),
        ("S_DF_CHEBYSHEV_FROM", DF_CHEBYSHEV_FROM as u64),
        ("S_DF_RESTORE", DF_RESTORE as u64),
        ("GUARD_KEEP", u64::from(GUARD_KEEP)),
        ("GUARD_RESTART", u64::from(GUARD_RESTART)),
        ("S_WORDS", WORDS as u64),
        ("NO_FAILURE", u64::from(NO_FAILURE)),
        ("HALT_FAILED", u64::from(HALT_FAILED)),
        ("HALT_DT", u64::from(HALT_DT)),
        ("HALT_OVERFLOW", u64::from(HALT_OVERFLOW)),
        ("HALT_LANDED", u64::from(HALT_LANDED)),
        ("HALT_CONTINUE", u64::from(HALT_CONTINUE)),
        ("FAIL_SOLVE", 0),
        ("FAIL_POSITION", 1),
        ("FAIL_VELOCITY", 2),
        ("FAIL_DENSITY", 3),
    ]
}

/// Reads the f32 stored in word `k`.
pub fn f32_at(words: &[u32], k: usize) -> f32 {
    f32::from_bits(words[k])
}

/// Reads the 64-bit counter stored in words `k` (low) and `k + 1` (high).
pub fn u64_at(words: &[u32], k: usize) -> u64 {
    u64::from(words[k]) | (u64::from(words[k + 1]) << 32)
}

/// The status words a batch starts from: nothing halted, no step taken,
/// `remaining` simulated time allowed, `speed` (f32 bits) as the last
/// completed step's largest speed, and `damping` simulated time left in the
/// damping phase.
pub fn initial(remaining: f32, speed: u32, damping: f32) -> Vec<u32> {
    let mut w = vec![0u32; LEN];
    w[FAIL] = NO_FAILURE;
    w[NBR_MIN] = u32::MAX;
    w[REMAINING] = remaining.to_bits();
    w[MAX_SPEED] = speed;
    w[DAMP_LEFT] = damping.to_bits();
    w
}
