// The guard of DFSPH's Jacobi iterates (`dfsph::guard`), the first pass of
// each iteration: what the latest check asked (st::S_DF_ACTION). KEEP: the
// iterate (stiffnesses, residual, pressure accelerations) is the solve's
// best, copied aside. RESTART: the solve goes on from its best (the
// Chebyshev recurrence's previous iterate too). It acts also after the
// group is done, where the check that finished it asked (the next check
// clears the word); the restore pass after the group covers a check that
// was the group's last.
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(25) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(26) var<storage, read_write> r: array<f32>;
@group(0) @binding(27) var<storage, read_write> ap: array<vec4<f32>>;
@group(0) @binding(30) var<storage, read_write> prev: array<f32>;
@group(0) @binding(32) var<storage, read_write> best_kr: array<vec2<f32>>;
@group(0) @binding(33) var<storage, read_write> best_ap: array<vec4<f32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let action = st::word(st::S_DF_ACTION);
  if (action == st::GUARD_KEEP) {
    best_kr[i] = vec2<f32>(kappa[i], r[i]);
    best_ap[i] = ap[i];
  } else if (action == st::GUARD_RESTART) {
    let b = best_kr[i];
    kappa[i] = b.x;
    prev[i] = b.x;
    r[i] = b.y;
    ap[i] = best_ap[i];
  }
}
