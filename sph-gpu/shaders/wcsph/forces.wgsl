// The acceleration of every particle: its force terms (`sph::terms`, and
// the generated walls), one line each, as `sph_cpu::scheme::wcsph::forces`
// adds them. Reduces the largest |a| for the CFL step, and
// (DIFFUSION_LIMIT) the largest density-diffusion stiffness `k_i = D
// sum_j m_j / rho_j |gf_ij|` on the density kernel (as
// `sph_cpu::scheme::wcsph::forces` sums it). DFSPH: every term
// but pressure's (its solves add that), the walls' hydrostatic term
// included.
#import sph::params::{params, thread_index, gravity}
#import sph::status as st
#import sph::reduce::wg_max
#import sph::particles::{mass, rho, prs, position, velocity, vec4_of}
#import sph::roles::{pressure_gf, density_gf}
#import sph::pairs::pair
#import sph::lanes
#import sph::terms
#import sph::geometry::{sdf, wall_terms, wall_friction, wall_no_slip}
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(14) var<storage, read_write> acc_out: array<vec4<f32>>;
#ifdef DFSPH
// The latest density solve's stiffnesses (carried field 0, reordered with
// the particles).
@group(0) @binding(21) var<storage, read> carried: array<f32>;
#endif

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted();
  var amag = 0.0;
  var stiffness = 0.0;
  if (live) {
    let xi = position(i);
    let vi = velocity(i);
    let rhoi = rho[i];
    let pi = prs[i];
    let pr2i = pi / (rhoi * rhoi);
    // The pair sums in the CPU's lane order (`sph::lanes`,
    // `sph_cpu::physics::pair_sums`): neighbour k within h (the particle
    // itself counted, adding nothing) to partial k % BLOCK, k = within.
    var sum_p = lanes::lane_sum_vec();
    var sum_v = lanes::lane_sum_vec();
    var sum_k = lanes::lane_sum();
    var within = 0u;
    var ranges = nbrs::ranges(i, xi);
    while (nbrs::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, nbrs::at(i, t));
        if (p.dist_sq >= params.h_sq) {
          continue;
        }
        let b = within % lanes::BLOCK;
        within += 1u;
        if (p.j == i) {
          continue;
        }
        let d = sqrt(p.dist_sq);
        let gf = pressure_gf(d);
#ifndef DFSPH
        lanes::add_vec(&sum_p, b, terms::pressure_pair(i, p.j, p.r, gf, pi, pr2i));
#endif
#ifdef VISCOSITY
        lanes::add_vec(&sum_v, b, terms::viscosity_pair(i, p.j, p.r, p.dist_sq, d, gf, vi, rhoi));
#endif
#ifdef DIFFUSION_LIMIT
        lanes::add_at(&sum_k, b, mass[p.j] / rho[p.j] * abs(density_gf(d)));
#endif
      }
    }
    stiffness = lanes::join(sum_k);
    var a = terms::pressure_acceleration(lanes::join_vec(sum_p), rhoi);
#ifdef VISCOSITY
    a += terms::viscosity_acceleration(lanes::join_vec(sum_v), rhoi);
#endif
#ifdef GRAVITY
    a += gravity();
#endif
#ifdef WALLS_PENALTY
    a += terms::penalty_acceleration(sdf(xi));
#endif
#ifdef WALLS_DENSITY_MAP
    let e = sdf(xi);
    if (e.phi < params.h) {
#ifdef DFSPH
      // The mirrored wall's pressure beyond the particle's own (its solves
      // take that), at the latest density solve's pressure.
      let latest = carried[i] * rhoi * rhoi;
      a += terms::wall_hydrostatic_acceleration(wall_terms(xi, e), latest, rhoi);
#else
      a += terms::wall_pressure_acceleration(wall_terms(xi, e), pi, rhoi);
#endif
#ifdef WALL_FRICTION
      a += wall_friction(xi, e, vi);
#endif
#ifdef WALL_NO_SLIP
      // Morris's no-slip walls: nu (rho + rho0) / rho S v (params.mu holds nu).
      a += wall_no_slip(xi, e, vi) * (params.mu * (rhoi + params.rest_density) / rhoi);
#endif
    }
#endif
    acc_out[i] = vec4_of(a);
    amag = length(a);
    if (!st::finite(amag)) {
      amag = st::infinity();
    }
  }
  let amax = wg_max(lid, bitcast<u32>(amag));
  if (lid == 0u) {
    st::max_word(st::S_MAX_ACC, amax);
  }
#ifdef DIFFUSION_LIMIT
  // Non-negative finite f32 bits order as u32; a non-finite sum stops the
  // step at dt_min (the CFL step's failure).
  var k = stiffness * params.diffusion;
  if (!st::finite(k)) {
    k = st::infinity();
  }
  let kmax = wg_max(lid, bitcast<u32>(k));
  if (lid == 0u) {
    st::max_word(st::S_MAX_DIFFUSION, kmax);
  }
#endif
}
