// One power iteration of DFSPH's relaxation estimate: the vector (carried
// field 2) becomes y / |y|, unless the iteration has ended.
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(21) var<storage, read_write> carried: array<f32>;
@group(0) @binding(26) var<storage, read> y: array<f32>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted() || st::word(st::S_DF_SKIP) != 0u) {
    return;
  }
  let scale = 1.0 / st::f32_word(st::S_DF_NORM);
  carried[2u * params.n + i] = y[i] * scale;
}
