// The relaxation test scheme's weighted density rho_i(s) = sum_j m_j s_j
// W_ij (plus the walls' share), and its residual |rho0 - rho_i(s)| / rho0
// summed for the iteration's check. Inside the iterated group it does
// nothing once the group is done.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::reduce::wg_sum
#import sph::particles::{mass, position}
#import sph::roles::density_w
#import sph::pairs::pair
#import sph::lanes
#import sph::geometry::{sdf, wall_terms}
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(11) var<storage, read_write> rho_out: array<f32>;
@group(0) @binding(21) var<storage, read> carried: array<f32>;

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted() && !st::iteration_done();
  var err = 0.0;
  if (live) {
    let xi = position(i);
    // In the CPU's lane order (`sph::lanes`).
    var acc = lanes::lane_sum();
    var ranges = nbrs::ranges(i, xi);
    while (nbrs::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, nbrs::at(i, t));
        if (p.dist_sq >= params.h_sq) {
          continue;
        }
        lanes::add(&acc, mass[p.j] * carried[p.j] * density_w(sqrt(p.dist_sq)));
      }
    }
    var sum = lanes::join(acc);
#ifdef WALLS_DENSITY_MAP
    let e = sdf(xi);
    if (e.phi < params.h) {
      sum += params.rest_density * wall_terms(xi, e).share;
    }
#endif
    rho_out[i] = sum;
    err = abs(params.rest_density - sum) / params.rest_density;
    if (!st::finite(sum) || sum <= 0.0) {
      st::fail(i, st::FAIL_DENSITY);
      err = 1.0;
    }
  }
  let esum = wg_sum(lid, st::error_word(err));
  if (lid == 0u) {
    st::add_wide(st::S_ITER_RESIDUAL, esum);
  }
}
