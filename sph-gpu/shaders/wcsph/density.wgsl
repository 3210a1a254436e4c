// Density and pressure of every particle: summed over its neighbours (and
// the walls' share), or with CONTINUITY the continuity equation's density
// carried in the velocities' w. Reduces the density error; without
// neighbour lists it also counts the neighbours.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::reduce::{wg_max, wg_sum}
#import sph::neighbour_stats
#import sph::particles::{mass, vel, position}
#import sph::roles::density_w
#import sph::pairs::pair
#import sph::eos::pressure
#import sph::geometry::{sdf, wall_terms}
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(11) var<storage, read_write> rho_out: array<f32>;
@group(0) @binding(13) var<storage, read_write> prs_out: array<f32>;

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted();
  var count = 0u;
  var err = 0.0;
  if (live) {
    let xi = position(i);
    var sum = 0.0;
#ifdef CONTINUITY
#ifndef NEIGHBOUR_LISTS
    var ranges = nbrs::ranges(i, xi);
    while (nbrs::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, nbrs::at(i, t));
        count += select(0u, 1u, p.dist_sq < params.h_sq);
      }
    }
#endif
    sum = vel[i].w;
#else
    var ranges = nbrs::ranges(i, xi);
    while (nbrs::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, nbrs::at(i, t));
        if (p.dist_sq >= params.h_sq) {
          continue;
        }
        sum += mass[p.j] * density_w(sqrt(p.dist_sq));
        count++;
      }
    }
#ifdef WALLS_DENSITY_MAP
    let e = sdf(xi);
    if (e.phi < params.h) {
      sum += params.rest_density * wall_terms(xi, e).share;
    }
#endif
#endif
    rho_out[i] = sum;
    prs_out[i] = pressure(sum);
    err = abs(sum - params.rest_density) / params.rest_density;
    if (!st::finite(sum) || sum <= 0.0) {
      st::fail(i, st::FAIL_DENSITY);
      err = 1.0;
    }
  }
#ifndef NEIGHBOUR_LISTS
  neighbour_stats::record(lid, count, live);
#endif
  let emax = wg_max(lid, bitcast<u32>(err));
  let esum = wg_sum(lid, st::error_word(err));
  if (lid == 0u) {
    st::max_word(st::S_MAX_DERR, emax);
    st::add_wide(st::S_DERR_SUM, esum);
  }
}
