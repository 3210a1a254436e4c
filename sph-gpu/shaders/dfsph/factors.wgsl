// DFSPH's factors (`dfsph::operator::diagonal`): A_ii / dt^2 = |sum_j m_j
// grad W_ij + 2 rho0 grad Gamma_i|^2 + m_i sum_j m_j |grad W_ij|^2, and the
// mirrored walls' 2 rho0 grad Gamma_i (zero away from them) for the solves'
// sums.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::{mass, position, vec4_of}
#import sph::pairs::pair
#import sph::dfsph::{grad_w, WALL_MIRROR}
#import sph::geometry::{sdf, wall_terms}
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(23) var<storage, read_write> diag_out: array<f32>;
@group(0) @binding(28) var<storage, read_write> wall_grad_out: array<vec4<f32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let xi = position(i);
  var sum = vec#{DIM}<f32>(0.0);
  var sum2 = 0.0;
  var ranges = nbrs::ranges(i, xi);
  while (nbrs::next_range(&ranges)) {
    for (var t = ranges.start; t < ranges.end; t++) {
      let p = pair(xi, nbrs::at(i, t));
      if (p.j == i || p.dist_sq >= params.h_sq) {
        continue;
      }
      let g = grad_w(p.r, p.dist_sq);
      sum += g * mass[p.j];
      sum2 += mass[p.j] * dot(g, g);
    }
  }
  var wg = vec#{DIM}<f32>(0.0);
#ifdef WALLS_DENSITY_MAP
  let e = sdf(xi);
  if (e.phi < params.h) {
    wg = wall_terms(xi, e).share_grad * (params.rest_density * WALL_MIRROR);
  }
#endif
  let s = sum + wg;
  diag_out[i] = dot(s, s) + mass[i] * sum2;
  wall_grad_out[i] = vec4_of(wg);
}
