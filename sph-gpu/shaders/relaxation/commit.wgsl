// The relaxed densities' pressures, and the particles' largest speed
// (nothing moves: the state's velocities).
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::reduce::wg_max
#import sph::particles::{rho, velocity}
#import sph::eos::pressure

@group(0) @binding(13) var<storage, read_write> prs_out: array<f32>;

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted();
  var speed = 0.0;
  if (live) {
    prs_out[i] = pressure(rho[i]);
    speed = length(velocity(i));
  }
  let smax = wg_max(lid, bitcast<u32>(speed));
  if (lid == 0u) {
    st::max_word(st::S_MAX_SPEED, smax);
  }
}
