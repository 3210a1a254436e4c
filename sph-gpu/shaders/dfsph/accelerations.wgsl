// DFSPH's pressure accelerations of the stiffnesses (`operator::
// accelerations`): ap_i = -(sum_j m_j (kappa_i + kappa_j) grad W_ij +
// 2 rho0 grad Gamma_i kappa_i, the mirrored wall's). Inside an iterated group it does nothing
// once the group is done.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::{mass, position, vecd, vec4_of}
#import sph::pairs::pair
#import sph::dfsph::grad_w
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(25) var<storage, read> kappa: array<f32>;
@group(0) @binding(27) var<storage, read_write> ap_out: array<vec4<f32>>;
@group(0) @binding(28) var<storage, read> wall_grad: array<vec4<f32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted() || st::iteration_done()) {
    return;
  }
  let xi = position(i);
  let ki = kappa[i];
  var sum = vec#{DIM}<f32>(0.0);
  var ranges = nbrs::ranges(i, xi);
  while (nbrs::next_range(&ranges)) {
    for (var t = ranges.start; t < ranges.end; t++) {
      let p = pair(xi, nbrs::at(i, t));
      if (p.j == i || p.dist_sq >= params.h_sq) {
        continue;
      }
      sum += grad_w(p.r, p.dist_sq) * (mass[p.j] * (ki + kappa[p.j]));
    }
  }
  ap_out[i] = vec4_of(-(sum + vecd(wall_grad[i]) * ki));
}
