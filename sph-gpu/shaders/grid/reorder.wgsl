// The state permuted into bucket order, into the scratch side (memory
// locality: the particles of a cell become contiguous). CARRIED: the
// scheme's carried field goes with them.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::{pos, vel, mass}

@group(0) @binding(4) var<storage, read_write> pos_out: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> vel_out: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> mass_out: array<f32>;
@group(0) @binding(9) var<storage, read> ids: array<u32>;
@group(0) @binding(10) var<storage, read_write> ids_out: array<u32>;
@group(0) @binding(18) var<storage, read> sorted: array<u32>;
#ifdef CARRIED
@group(0) @binding(21) var<storage, read> carried: array<f32>;
@group(0) @binding(22) var<storage, read_write> carried_out: array<f32>;
#endif

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let s = sorted[i];
  pos_out[i] = pos[s];
  vel_out[i] = vel[s];
  mass_out[i] = mass[s];
  ids_out[i] = ids[s];
#ifdef CARRIED
  for (var f = 0u; f < #{CARRIED_FIELDS}u; f++) {
    carried_out[f * params.n + i] = carried[f * params.n + s];
  }
#endif
}
