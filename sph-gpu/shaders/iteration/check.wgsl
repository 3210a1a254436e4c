// Closes one iteration of group GROUP (one thread): the residual is the
// mean of the per-particle measures the body summed (fixed point); at the
// group's tolerance, or at its most iterations, the group is done and its
// remaining passes do nothing.
#import sph::params::params
#import sph::status as st

@compute @workgroup_size(1)
fn main() {
  if (st::halted() || st::iteration_done()) {
    return;
  }
  let count = st::word(st::S_ITER_COUNT) + 1u;
  st::set_word(st::S_ITER_COUNT, count);
  let residual = st::read_wide(st::S_ITER_RESIDUAL) / (st::DERR_SCALE * f32(max(params.n, 1u)));
  st::clear_wide(st::S_ITER_RESIDUAL);
  st::set_f32_word(st::S_ITER_LAST, residual);
  if (residual <= params.iter_tolerance[#{GROUP}u] || count >= params.iter_max[#{GROUP}u]) {
    st::set_word(st::S_ITER_DONE, 1u);
  }
}
