// Closes DFSPH's Jacobi solve on its best iterate (`dfsph::finish`): the
// best stiffnesses and pressure accelerations restored where the solve
// stopped short of its tolerance on a worse iterate (the check's
// st::S_DF_RESTORE), or where the group's last check restarted the solve
// and no guard pass followed it.
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(25) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(27) var<storage, read_write> ap: array<vec4<f32>>;
@group(0) @binding(32) var<storage, read> best_kr: array<vec2<f32>>;
@group(0) @binding(33) var<storage, read> best_ap: array<vec4<f32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let restart = st::word(st::S_DF_ACTION) == st::GUARD_RESTART;
  if (restart || st::word(st::S_DF_RESTORE) != 0u) {
    kappa[i] = best_kr[i].x;
    ap[i] = best_ap[i];
  }
}
