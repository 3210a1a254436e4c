// Density and pressure of every particle: summed over its neighbours (and
// the walls' share), or with CONTINUITY the continuity equation's density
// carried in the velocities' w (DFSPH's transported density: the summed
// one too, into the end-of-step densities' buffer, which its divergence
// source reads before the transport pass overwrites it). Reduces the
// density error; without neighbour lists it also counts the neighbours.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::reduce::{wg_max, wg_sum}
#import sph::neighbour_stats
#import sph::particles::{mass, vel, position}
#import sph::roles::density_w
#import sph::pairs::pair
#import sph::lanes
#import sph::eos::pressure
#import sph::geometry::{sdf, wall_terms}
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(11) var<storage, read_write> rho_out: array<f32>;
#ifdef CONTINUITY
#ifdef DFSPH
@group(0) @binding(12) var<storage, read_write> summed_out: array<f32>;
#endif
#endif
@group(0) @binding(13) var<storage, read_write> prs_out: array<f32>;

// The summed density of particle i at xi (its neighbours and the walls'
// share); its neighbours within h counted into count. The neighbours add
// in the CPU's lane order (`sph::lanes`).
fn summed(i: u32, xi: vec#{DIM}<f32>, count: ptr<function, u32>) -> f32 {
  var acc = lanes::lane_sum();
  var ranges = nbrs::ranges(i, xi);
  while (nbrs::next_range(&ranges)) {
    for (var t = ranges.start; t < ranges.end; t++) {
      let p = pair(xi, nbrs::at(i, t));
      if (p.dist_sq >= params.h_sq) {
        continue;
      }
      lanes::add(&acc, mass[p.j] * density_w(sqrt(p.dist_sq)));
      *count += 1u;
    }
  }
  var sum = lanes::join(acc);
#ifdef WALLS_DENSITY_MAP
  let e = sdf(xi);
  if (e.phi < params.h) {
    sum += params.rest_density * wall_terms(xi, e).share;
  }
#endif
  return sum;
}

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
#ifdef CONTINUITY
#ifdef DFSPH
    // DFSPH's divergence solve tests the summed density for particles
    // short of neighbours (`dfsph::SPARSE`); the step's is transported.
    summed_out[i] = summed(i, xi, &count);
#else
#ifndef NEIGHBOUR_LISTS
    var ranges = nbrs::ranges(i, xi);
    while (nbrs::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, nbrs::at(i, t));
        count += select(0u, 1u, p.dist_sq < params.h_sq);
      }
    }
#endif
#endif
    let sum = vel[i].w;
#else
    let sum = summed(i, xi, &count);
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
