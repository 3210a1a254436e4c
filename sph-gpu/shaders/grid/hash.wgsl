// The bucket of each particle's cell, and the buckets' counts.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::position
#import sph::grid::{bucket_of, cell_of}

@group(0) @binding(15) var<storage, read_write> bucket: array<u32>;
@group(0) @binding(16) var<storage, read_write> counts: array<atomic<u32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let b = bucket_of(cell_of(position(i)));
  bucket[i] = b;
  atomicAdd(&counts[b], 1u);
}
