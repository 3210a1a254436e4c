// Richardson's step of the relaxation test scheme: s_i += (rho0 -
// rho_i(s)) / rho0.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::rho

@group(0) @binding(21) var<storage, read_write> carried: array<f32>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted() || st::iteration_done()) {
    return;
  }
  carried[i] += (params.rest_density - rho[i]) / params.rest_density;
}
