// Starts a step (one thread): the per-step status words are reset, the
// largest speed of the last step kept for the CFL limit.
#import sph::status as st

@compute @workgroup_size(1)
fn main() {
  if (st::halted()) {
    return;
  }
  st::set_word(st::S_PREV_SPEED, st::word(st::S_MAX_SPEED));
  st::set_word(st::S_MAX_SPEED, 0u);
  st::set_word(st::S_FAIL, st::NO_FAILURE);
  st::set_word(st::S_MAX_DERR, 0u);
  st::set_word(st::S_NBR_MAX, 0u);
  st::set_word(st::S_NBR_MIN, 0xffffffffu);
  st::clear_wide(st::S_NBR_SUM);
  st::set_word(st::S_MAX_ACC, 0u);
  st::set_word(st::S_MAX_DIFFUSION, 0u);
  st::clear_wide(st::S_DERR_SUM);
  st::set_word(st::S_LANDED, 0u);
  st::set_word(st::S_OUTSIDE, 0u);
  st::set_word(st::S_ITERATIONS, 0u);
  st::set_word(st::S_ITER_DONE, 0u);
  st::set_word(st::S_ITER_COUNT, 0u);
#ifdef DFSPH
  st::set_word(st::S_DF_ITERS, 0u);
  st::set_word(st::S_DF_ITERS + 1u, 0u);
  st::set_word(st::S_DF_ERROR, 0u);
  st::set_word(st::S_DF_ERROR + 1u, 0u);
  st::set_word(st::S_DF_LAMBDA, 0u);
  st::set_word(st::S_DF_SKIP, 0u);
  st::set_f32_word(st::S_DF_OMEGA, 1.0);
  st::set_word(st::S_DF_ANY, 0u);
  st::clear_wide(st::S_DF_COLD);
#endif
}
