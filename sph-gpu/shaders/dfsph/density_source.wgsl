// The density solve's source and warm start (`dfsph::density_source`,
// `start`): b_i = rho_i + dt (D v*)_i - rho0 with the predicted
// velocities v*, the stiffnesses from WARM_START of the carried ones
// (field 0) where b > 0, zero elsewhere, and the cold start's error
// mean(max(b, 0)) / rho0 summed.
#define RATE_PREDICTED
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::rho
#import sph::dfsph::{WARM_START, record_start}
#import sph::density_rate::rate

@group(0) @binding(21) var<storage, read> carried: array<f32>;
@group(0) @binding(24) var<storage, read_write> source_out: array<f32>;
@group(0) @binding(25) var<storage, read_write> kappa_out: array<f32>;

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted();
  var cold = 0.0;
  var nonzero = false;
  if (live) {
    let dt = st::f32_word(st::S_DT);
    let b = rho[i] + dt * rate(i) - params.rest_density;
    source_out[i] = b;
    let c = carried[i];
    kappa_out[i] = select(0.0, c * WARM_START, b > 0.0);
    nonzero = c != 0.0;
    cold = max(b, 0.0) / params.rest_density;
  }
  record_start(lid, cold, nonzero);
}
