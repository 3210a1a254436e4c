// DFSPH's first step: the power iteration's start vector (carried field
// 2), from each particle's id as `dfsph::relaxation` makes it: a
// deterministic start with every mode in it.
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(9) var<storage, read> ids: array<u32>;
@group(0) @binding(21) var<storage, read_write> carried: array<f32>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let h = ids[i] * 2654435761u;
  carried[2u * params.n + i] = f32(h >> 8u) / 16777216.0 - 0.5;
}
