// The permuted state copied back to the current side; the bucket order
// becomes the identity.
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(3) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> pos_in: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> vel_in: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> mass: array<f32>;
@group(0) @binding(8) var<storage, read> mass_in: array<f32>;
@group(0) @binding(9) var<storage, read_write> ids: array<u32>;
@group(0) @binding(10) var<storage, read> ids_in: array<u32>;
@group(0) @binding(18) var<storage, read_write> sorted: array<u32>;
#ifdef CARRIED
@group(0) @binding(21) var<storage, read_write> carried: array<f32>;
@group(0) @binding(22) var<storage, read> carried_in: array<f32>;
#endif

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  pos[i] = pos_in[i];
  vel[i] = vel_in[i];
  mass[i] = mass_in[i];
  ids[i] = ids_in[i];
  sorted[i] = i;
#ifdef CARRIED
  for (var f = 0u; f < #{CARRIED_FIELDS}u; f++) {
    carried[f * params.n + i] = carried_in[f * params.n + i];
  }
#endif
}
