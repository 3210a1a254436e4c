// The step's control (one thread): a neighbour list that overflowed halts
// the batch (the host regrows the lists and the step is taken again), a
// failed particle halts it; then dt, fixed or with CFL the bounded CFL
// step (`sph_core::bounded_cfl_step`) from the previous step's largest
// speed, this step's largest |a| and (DIFFUSION_LIMIT) largest density
// diffusion stiffness, shortened to land on the time limit
// (with CFL, halved where it would leave a sliver).
#import sph::params::params
#import sph::status as st

@compute @workgroup_size(1)
fn main() {
  if (st::halted()) {
    return;
  }
  if (st::word(st::S_NBR_MAX) > params.cap) {
    st::set_word(st::S_HALT, st::HALT_OVERFLOW);
    return;
  }
  if (st::failed()) {
    st::set_word(st::S_HALT, st::HALT_FAILED);
    return;
  }
  var dt = params.dt_fixed;
#ifdef CFL
  let vmax = st::f32_word(st::S_PREV_SPEED);
  let amax = st::f32_word(st::S_MAX_ACC);
  dt = params.dt_max;
  if (params.sound_speed + vmax > 0.0) {
    dt = min(dt, params.lambda_v * params.h / (params.sound_speed + vmax));
  }
  if (amax > 0.0 && st::finite(amax)) {
    dt = min(dt, params.lambda_f * sqrt(params.h / amax));
  }
  if (params.nu > 0.0) {
    dt = min(dt, params.lambda_nu * params.h * params.h / params.nu);
  }
#ifdef DIFFUSION_LIMIT
  // The density diffusion's stability (`sph_core::diffusion_time_step`).
  let kmax = st::f32_word(st::S_MAX_DIFFUSION);
  if (kmax > 0.0) {
    dt = min(dt, params.lambda_delta / kmax);
  }
#endif
  if (dt < params.dt_min) {
    st::set_f32_word(st::S_FAILED_DT, dt);
    st::set_word(st::S_HALT, st::HALT_DT);
    return;
  }
#endif
  let remaining = st::f32_word(st::S_REMAINING);
  if (dt >= remaining) {
    dt = remaining;
    st::set_word(st::S_LANDED, 1u);
  }
#ifdef CFL
  // No CFL step lands shorter than half of itself
  // (`sph_core::landing_step`).
  else if (2.0 * dt > remaining) {
    dt = 0.5 * remaining;
  }
#endif
  st::set_f32_word(st::S_DT, dt);
}
