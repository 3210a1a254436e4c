// One power iteration of DFSPH's relaxation estimate: its vector (carried
// field 2) into the stiffnesses, whose accelerations the next pass takes.
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(21) var<storage, read> carried: array<f32>;
@group(0) @binding(25) var<storage, read_write> kappa_out: array<f32>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  kappa_out[i] = carried[2u * params.n + i];
}
