// The relaxed Jacobi sweep projected onto kappa >= 0, accelerated by the
// Chebyshev semi-iteration (`dfsph::jacobi_update`): y_i = max(0, kappa_i
// + omega r_i / A_ii), kappa_i <- max(0, w (y_i - prev_i) + prev_i) with w
// the weight of the group's iteration count (y itself at the first), prev
// <- kappa. It does nothing once the group is done. With TENSION (the
// pressure may pull) there is no projection.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::dfsph::chebyshev_weight

@group(0) @binding(23) var<storage, read> diag: array<f32>;
@group(0) @binding(25) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(26) var<storage, read> r: array<f32>;
@group(0) @binding(30) var<storage, read_write> prev: array<f32>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted() || st::iteration_done()) {
    return;
  }
  let dt = st::f32_word(st::S_DT);
  let omega = st::f32_word(st::S_DF_OMEGA);
  // The Chebyshev recurrence counts from the solve's start or its latest
  // restart (`dfsph::guard`).
  let count = st::word(st::S_ITER_COUNT);
  let k = count - min(st::word(st::S_DF_CHEBYSHEV_FROM), count);
  let a = diag[i] * (dt * dt);
  let old = kappa[i];
  var y = 0.0;
  if (a > 0.0) {
#ifdef TENSION
    y = old + omega * r[i] / a;
#else
    y = max(old + omega * r[i] / a, 0.0);
#endif
  }
  var next = y;
  if (k > 0u) {
    let p = prev[i];
#ifdef TENSION
    next = chebyshev_weight(k) * (y - p) + p;
#else
    next = max(chebyshev_weight(k) * (y - p) + p, 0.0);
#endif
  }
  prev[i] = old;
  kappa[i] = next;
}
