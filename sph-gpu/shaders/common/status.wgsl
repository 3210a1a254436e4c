// The status words every pass reads and writes (`sph_gpu::status` on the
// host; a test compares the constants). Once HALT is non-zero every later
// pass of the batch does nothing, so the last good state stays in its
// buffers; inside an iterated group, ITER_DONE turns the remaining groups
// into no-ops.
#define_import_path sph::status

const S_GUARD: u32 = 0u;
const S_FAIL: u32 = 1u;
const S_MAX_SPEED: u32 = 2u;
const S_MAX_DERR: u32 = 3u;
const S_NBR_MAX: u32 = 4u;
const S_NBR_MIN: u32 = 5u;
const S_NBR_SUM: u32 = 6u;
const S_MAX_ACC: u32 = 8u;
const S_HALT: u32 = 9u;
const S_STEPS: u32 = 10u;
const S_DT: u32 = 11u;
const S_REMAINING: u32 = 12u;
const S_PREV_SPEED: u32 = 13u;
const S_DERR_SUM: u32 = 14u;
const S_LANDED: u32 = 16u;
const S_FAILED_DT: u32 = 17u;
const S_DAMP_LEFT: u32 = 18u;
const S_OUTSIDE: u32 = 19u;
const S_ITER_COUNT: u32 = 20u;
const S_ITER_DONE: u32 = 21u;
const S_ITER_RESIDUAL: u32 = 22u;
const S_ITERATIONS: u32 = 24u;
const S_ITER_LAST: u32 = 25u;
const S_DF_ITERS: u32 = 26u;
const S_DF_ERROR: u32 = 28u;
const S_DF_OMEGA: u32 = 30u;
const S_DF_LAMBDA: u32 = 31u;
const S_DF_SKIP: u32 = 32u;
const S_DF_NORM: u32 = 33u;
const S_DF_COLD: u32 = 34u;
const S_DF_ANY: u32 = 36u;
const S_DF_WARM: u32 = 37u;
const S_DF_PREVIOUS: u32 = 38u;
const S_DF_RISES: u32 = 39u;
const S_BATCH_ITERATIONS: u32 = 40u;
const S_BATCH_UNCONVERGED: u32 = 42u;
const S_ITER_GROUP: u32 = 43u;
const S_GROUP_MOST: u32 = 44u;
const S_MAX_DIFFUSION: u32 = 48u;
const S_DF_MEAN: u32 = 49u;
const S_DF_BEST: u32 = 50u;
const S_DF_ACTION: u32 = 51u;
const S_DF_CHEBYSHEV_FROM: u32 = 52u;
const S_DF_RESTORE: u32 = 53u;
const GUARD_KEEP: u32 = 1u;
const GUARD_RESTART: u32 = 2u;
const S_WORDS: u32 = 54u;

const NO_FAILURE: u32 = 4294967295u;
const HALT_FAILED: u32 = 1u;
const HALT_DT: u32 = 2u;
const HALT_OVERFLOW: u32 = 3u;
const HALT_LANDED: u32 = 4u;
const HALT_CONTINUE: u32 = 5u;
// Failure codes: particle * 4 + what.
const FAIL_SOLVE: u32 = 0u;
const FAIL_POSITION: u32 = 1u;
const FAIL_VELOCITY: u32 = 2u;
const FAIL_DENSITY: u32 = 3u;
// Fixed-point scale of the 64-bit sums of per-particle errors.
const DERR_SCALE: f32 = 1048576.0;

// A particle's error as a fixed-point word for those sums, clamped to 1 so
// that a workgroup's sum cannot overflow.
fn error_word(e: f32) -> u32 {
  return u32(min(e, 1.0) * DERR_SCALE);
}

@group(0) @binding(1) var<storage, read_write> status: array<atomic<u32>>;

fn word(k: u32) -> u32 {
  return atomicLoad(&status[k]);
}

fn set_word(k: u32, v: u32) {
  atomicStore(&status[k], v);
}

fn f32_word(k: u32) -> f32 {
  return bitcast<f32>(atomicLoad(&status[k]));
}

fn set_f32_word(k: u32, v: f32) {
  atomicStore(&status[k], bitcast<u32>(v));
}

// Whether the batch has stopped.
fn halted() -> bool {
  return atomicLoad(&status[S_HALT]) != 0u;
}

// Whether the iterated group under way has converged (or reached its
// maximum): its remaining passes do nothing.
fn iteration_done() -> bool {
  return atomicLoad(&status[S_ITER_DONE]) != 0u;
}

// Reports particle `i` failing the stability check on `what`; the lowest
// code wins.
fn fail(i: u32, what: u32) {
  atomicMin(&status[S_FAIL], i * 4u + what);
}

fn failed() -> bool {
  return atomicLoad(&status[S_FAIL]) != NO_FAILURE;
}

// Adds `x` to the 64-bit counter in words k (low) and k + 1 (high).
fn add_wide(k: u32, x: u32) {
  let old = atomicAdd(&status[k], x);
  if (old + x < old) {
    atomicAdd(&status[k + 1u], 1u);
  }
}

// The 64-bit counter in words k and k + 1, as f32.
fn read_wide(k: u32) -> f32 {
  return f32(atomicLoad(&status[k + 1u])) * 4294967296.0 + f32(atomicLoad(&status[k]));
}

fn clear_wide(k: u32) {
  atomicStore(&status[k], 0u);
  atomicStore(&status[k + 1u], 0u);
}

fn max_word(k: u32, v: u32) {
  atomicMax(&status[k], v);
}

fn min_word(k: u32, v: u32) {
  atomicMin(&status[k], v);
}

fn add_word(k: u32, v: u32) {
  atomicAdd(&status[k], v);
}

// Whether `x` is finite (neither infinite nor NaN).
fn finite(x: f32) -> bool {
  return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// +infinity, where a non-finite value must win a maximum.
fn infinity() -> f32 {
  return bitcast<f32>(0x7f800000u);
}
