// Starts DFSPH's solve GROUP (one thread; `dfsph::start`): the warm start
// (the carried stiffnesses, whose error the residual pass summed) where a
// carried stiffness is non-zero and it starts no worse than zero
// stiffnesses, else the cold start; the start's error opens the watch on
// a rising error and the guard's best.
#import sph::params::params
#import sph::status as st

@compute @workgroup_size(1)
fn main() {
  if (st::halted()) {
    return;
  }
  let scale = st::DERR_SCALE * f32(max(params.n, 1u));
  let warm_error = st::read_wide(st::S_ITER_RESIDUAL) / scale;
  let cold_error = st::read_wide(st::S_DF_COLD) / scale;
  st::clear_wide(st::S_ITER_RESIDUAL);
  st::clear_wide(st::S_DF_COLD);
  let warm = st::word(st::S_DF_ANY) != 0u && warm_error <= cold_error;
  st::set_word(st::S_DF_ANY, 0u);
  st::set_word(st::S_DF_WARM, select(0u, 1u, warm));
  let start = select(cold_error, warm_error, warm);
  st::set_f32_word(st::S_DF_PREVIOUS, start);
  st::set_word(st::S_DF_RISES, 0u);
  // The start is the solve's best so far (`dfsph::guard`): the commit
  // pass copies it aside.
  st::set_f32_word(st::S_DF_BEST, start);
  st::set_word(st::S_DF_ACTION, 0u);
  st::set_word(st::S_DF_CHEBYSHEV_FROM, 0u);
  st::set_word(st::S_DF_RESTORE, 0u);
  st::set_f32_word(st::S_ITER_LAST, start);
  st::set_f32_word(st::S_DF_ERROR + #{GROUP}u, start);
}
