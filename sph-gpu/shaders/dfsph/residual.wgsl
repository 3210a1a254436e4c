// DFSPH's residual r = b - A kappa = b + dt^2 (D ap)_i and the solve's
// error (`dfsph::solve_error`): the complementarity problem's natural
// residual |min(A_ii kappa_i, -r_i)| / rho0, summed (fixed point, each
// particle's clamped to 1) for the start's or the iteration's check. A
// non-finite residual fails the particle. Inside an iterated group it
// does nothing once the group is done.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::reduce::wg_sum
#import sph::particles::{mass, position, vecd}
#import sph::pairs::pair
#import sph::dfsph::grad_w
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(23) var<storage, read> diag: array<f32>;
@group(0) @binding(24) var<storage, read> source: array<f32>;
@group(0) @binding(25) var<storage, read> kappa: array<f32>;
@group(0) @binding(26) var<storage, read_write> r_out: array<f32>;
@group(0) @binding(27) var<storage, read> ap: array<vec4<f32>>;
@group(0) @binding(28) var<storage, read> wall_grad: array<vec4<f32>>;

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
    let dt = st::f32_word(st::S_DT);
    let dt2 = dt * dt;
    let xi = position(i);
    let ui = vecd(ap[i]);
    var sum = 0.0;
    var ranges = nbrs::ranges(i, xi);
    while (nbrs::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, nbrs::at(i, t));
        if (p.j == i || p.dist_sq >= params.h_sq) {
          continue;
        }
        sum += mass[p.j] * dot(ui - vecd(ap[p.j]), grad_w(p.r, p.dist_sq));
      }
    }
    let r = source[i] + dt2 * (sum + dot(vecd(wall_grad[i]), ui));
    r_out[i] = r;
    let push = kappa[i] * diag[i] * dt2;
    err = abs(min(push, -r)) / params.rest_density;
    if (!st::finite(r)) {
      st::fail(i, st::FAIL_SOLVE);
      err = 1.0;
    }
  }
  let esum = wg_sum(lid, u32(min(err, 1.0) * st::DERR_SCALE));
  if (lid == 0u) {
    st::add_wide(st::S_ITER_RESIDUAL, esum);
  }
}
