// The relaxed Jacobi update projected onto kappa >= 0
// (`dfsph::jacobi_update`): kappa_i <- max(0, kappa_i + omega r_i / A_ii).
// It does nothing once the group is done.
#import sph::params::{params, thread_index}
#import sph::status as st

@group(0) @binding(23) var<storage, read> diag: array<f32>;
@group(0) @binding(25) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(26) var<storage, read> r: array<f32>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted() || st::iteration_done()) {
    return;
  }
  let dt = st::f32_word(st::S_DT);
  let omega = st::f32_word(st::S_DF_OMEGA);
  let a = diag[i] * (dt * dt);
  if (a > 0.0) {
    kappa[i] = max(kappa[i] + omega * r[i] / a, 0.0);
  } else {
    kappa[i] = 0.0;
  }
}
