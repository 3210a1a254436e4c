// Particles into bucket order (after the scan made the counts offsets);
// the order within a bucket follows the atomics.
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(15) var<storage, read> bucket: array<u32>;
@group(0) @binding(16) var<storage, read> offsets: array<u32>;
@group(0) @binding(17) var<storage, read_write> cursor: array<atomic<u32>>;
@group(0) @binding(18) var<storage, read_write> sorted: array<u32>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let b = bucket[i];
  sorted[offsets[b] + atomicAdd(&cursor[b], 1u)] = i;
}
