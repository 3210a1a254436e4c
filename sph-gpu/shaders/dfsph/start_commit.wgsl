// A cold start of DFSPH's solve: zero stiffnesses, no pressure
// acceleration, the residual the source; either start copied aside as the
// solve's best (`dfsph::guard`).
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(24) var<storage, read> source: array<f32>;
@group(0) @binding(25) var<storage, read_write> kappa_out: array<f32>;
@group(0) @binding(26) var<storage, read_write> r_out: array<f32>;
@group(0) @binding(27) var<storage, read_write> ap_out: array<vec4<f32>>;
@group(0) @binding(32) var<storage, read_write> best_kr: array<vec2<f32>>;
@group(0) @binding(33) var<storage, read_write> best_ap: array<vec4<f32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  if (st::word(st::S_DF_WARM) == 0u) {
    kappa_out[i] = 0.0;
    ap_out[i] = vec4<f32>(0.0);
    r_out[i] = source[i];
  }
  best_kr[i] = vec2<f32>(kappa_out[i], r_out[i]);
  best_ap[i] = ap_out[i];
}
