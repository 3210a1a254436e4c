// Closes one iteration of group GROUP (one thread): the residual is the
// mean of the per-particle measures the body summed (fixed point); at the
// group's tolerance, or at its most iterations, the group is done and its
// remaining passes do nothing.
#import sph::params::params
#import sph::status as st
#ifdef DFSPH
#import sph::dfsph
#endif

@compute @workgroup_size(1)
fn main() {
  if (st::halted()) {
    return;
  }
  if (st::iteration_done()) {
#ifdef DFSPH
    // The guard pass before this check acted on the finishing check's
    // word.
    st::set_word(st::S_DF_ACTION, 0u);
#endif
    return;
  }
  st::set_word(st::S_ITER_GROUP, #{GROUP}u);
  let count = st::word(st::S_ITER_COUNT) + 1u;
  st::set_word(st::S_ITER_COUNT, count);
  var residual = st::read_wide(st::S_ITER_RESIDUAL) / (st::DERR_SCALE * f32(max(params.n, 1u)));
  st::clear_wide(st::S_ITER_RESIDUAL);
#ifdef DFSPH
  // DFSPH's guard (`dfsph::guard`): the iterate kept where it is the
  // solve's best; where its error is finite but beyond GROWN times the
  // best, the solve restarts from the best at half the relaxation, the
  // Chebyshev recurrence from its first weight. The next guard pass does
  // the copies.
  let best = st::f32_word(st::S_DF_BEST);
  var action = 0u;
  if (residual < best) {
    action = st::GUARD_KEEP;
    st::set_f32_word(st::S_DF_BEST, residual);
  } else if (st::finite(residual) && residual > dfsph::GROWN * best) {
    action = st::GUARD_RESTART;
    st::set_f32_word(st::S_DF_OMEGA, st::f32_word(st::S_DF_OMEGA) * 0.5);
    st::set_word(st::S_DF_CHEBYSHEV_FROM, count);
    st::set_word(st::S_DF_RISES, 0u);
    st::set_f32_word(st::S_DF_PREVIOUS, best);
    residual = best;
  }
  st::set_word(st::S_DF_ACTION, action);
#endif
  st::set_f32_word(st::S_ITER_LAST, residual);
#ifdef DFSPH
  // DFSPH's watch on a rising error (`dfsph::watch_growth`): the Jacobi
  // relaxation is halved after RISES rising iterations in a row.
  var rises = 0u;
  if (residual > st::f32_word(st::S_DF_PREVIOUS)) {
    rises = st::word(st::S_DF_RISES) + 1u;
  }
  st::set_f32_word(st::S_DF_PREVIOUS, residual);
  if (rises >= dfsph::RISES) {
    st::set_f32_word(st::S_DF_OMEGA, st::f32_word(st::S_DF_OMEGA) * 0.5);
    rises = 0u;
  }
  st::set_word(st::S_DF_RISES, rises);
#endif
  let converged = residual <= params.iter_tolerance[#{GROUP}u];
  if (converged || count >= params.iter_max[#{GROUP}u]) {
    st::set_word(st::S_ITER_DONE, 1u);
    st::max_word(st::S_GROUP_MOST + #{GROUP}u, count);
#ifdef DFSPH
    st::set_word(st::S_DF_ITERS + #{GROUP}u, count);
    // A solve short of its tolerance ends on its best iterate (the
    // restore pass; `dfsph::finish`).
    let best_now = st::f32_word(st::S_DF_BEST);
    var reported = residual;
    if (!converged && best_now < residual) {
      reported = best_now;
      st::set_word(st::S_DF_RESTORE, 1u);
    }
    st::set_f32_word(st::S_DF_ERROR + #{GROUP}u, reported);
    if (!(reported <= params.iter_tolerance[#{GROUP}u])) {
      st::add_word(st::S_BATCH_UNCONVERGED, 1u);
    }
#endif
  }
}
