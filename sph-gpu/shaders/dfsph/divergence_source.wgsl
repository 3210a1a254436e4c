// The divergence solve's source and warm start (`dfsph::divergence_source`,
// `start`): b_i = dt (D v)_i (zero for particles short of neighbours,
// below SPARSE rho0), the stiffnesses from the carried ones (field 1, kept
// as kappa dt), and the cold start's error mean(max(b, 0)) / rho0 summed.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::reduce::wg_sum
#import sph::particles::{mass, rho, position, velocity, vecd}
#import sph::pairs::pair
#import sph::dfsph::{grad_w, SPARSE}
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(21) var<storage, read> carried: array<f32>;
@group(0) @binding(24) var<storage, read_write> source_out: array<f32>;
@group(0) @binding(25) var<storage, read_write> kappa_out: array<f32>;
@group(0) @binding(28) var<storage, read> wall_grad: array<vec4<f32>>;

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted();
  var cold = 0.0;
  var nonzero = 0u;
  if (live) {
    let dt = st::f32_word(st::S_DT);
    let xi = position(i);
    let ui = velocity(i);
    var sum = 0.0;
    var ranges = nbrs::ranges(i, xi);
    while (nbrs::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, nbrs::at(i, t));
        if (p.j == i || p.dist_sq >= params.h_sq) {
          continue;
        }
        sum += mass[p.j] * dot(ui - velocity(p.j), grad_w(p.r, p.dist_sq));
      }
    }
    var b = (sum + dot(vecd(wall_grad[i]), ui)) * dt;
    if (rho[i] < params.rest_density * SPARSE) {
      b = 0.0;
    }
    source_out[i] = b;
    let c = carried[params.n + i];
    kappa_out[i] = c * (1.0 / dt);
    nonzero = select(0u, 1u, c != 0.0);
    cold = max(b, 0.0) / params.rest_density;
  }
  let csum = wg_sum(lid, u32(min(cold, 1.0) * st::DERR_SCALE));
  let asum = wg_sum(lid, nonzero);
  if (lid == 0u) {
    st::add_wide(st::S_DF_COLD, csum);
    if (asum > 0u) {
      st::set_word(st::S_DF_ANY, 1u);
    }
  }
}
