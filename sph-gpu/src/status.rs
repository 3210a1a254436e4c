//! The status buffer: the words the step's shaders write, shared by the
//! host and the WGSL (emitted from here), so that a batch of steps runs with
//! one readback at its end.
//!
//! Per-step words are reset by the `begin` pass of each step; batch words
//! persist across the steps of one submission. Once `HALT` is non-zero every
//! later pass of the batch does nothing, so the state of the last completed
//! step stays in its buffers.

/// Guard activations, summed over the batch.
pub const GUARD: usize = 0;
/// Per step: smallest `particle * 4 + code` of a failing particle
/// (code 1 position, 2 velocity, 3 density), or [`NO_FAILURE`].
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
/// Words before the dt log.
pub const WORDS: usize = 20;
/// Most steps in one batch; the dt of completed step `k` is word
/// `WORDS + k`.
pub const MAX_BATCH: usize = 64;
/// Words in the status buffer.
pub const LEN: usize = WORDS + MAX_BATCH;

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

/// Fixed-point scale of [`DERR_SUM`].
pub const DERR_SCALE: f64 = (1u64 << 20) as f64;

/// The WGSL constants for the words above, and the helpers the passes use.
pub fn wgsl() -> String {
    format!(
        "const S_GUARD: u32 = {GUARD}u;
const S_FAIL: u32 = {FAIL}u;
const S_MAX_SPEED: u32 = {MAX_SPEED}u;
const S_MAX_DERR: u32 = {MAX_DENSITY_ERR}u;
const S_NBR_MAX: u32 = {NBR_MAX}u;
const S_NBR_MIN: u32 = {NBR_MIN}u;
const S_NBR_SUM: u32 = {NBR_SUM}u;
const S_MAX_ACC: u32 = {MAX_ACC}u;
const S_HALT: u32 = {HALT}u;
const S_STEPS: u32 = {STEPS}u;
const S_DT: u32 = {DT}u;
const S_REMAINING: u32 = {REMAINING}u;
const S_PREV_SPEED: u32 = {PREV_SPEED}u;
const S_DERR_SUM: u32 = {DERR_SUM}u;
const S_LANDED: u32 = {LANDED}u;
const S_FAILED_DT: u32 = {FAILED_DT}u;
const S_DAMP_LEFT: u32 = {DAMP_LEFT}u;
const S_WORDS: u32 = {WORDS}u;
const NO_FAILURE: u32 = {NO_FAILURE}u;
const HALT_FAILED: u32 = {HALT_FAILED}u;
const HALT_DT: u32 = {HALT_DT}u;
const HALT_OVERFLOW: u32 = {HALT_OVERFLOW}u;
const HALT_LANDED: u32 = {HALT_LANDED}u;
const DERR_SCALE: f32 = {DERR_SCALE:.1};
"
    )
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
