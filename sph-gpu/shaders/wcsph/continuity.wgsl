// The continuity equation's density at the end of the step (CONTINUITY),
// from the velocities the integration will give (each thread forms its
// neighbours' kicks): sum_j m_j (v_i - v_j) . grad W_ij, the walls' rate,
// and Molteni & Colagrossi's (2009) diffusion less its hydrostatic part
// (DISSIPATIVE: each pair's excess limited by minmod); with a clamped
// equation of state (CLAMP_NEGATIVE) at least the rest density.
#import sph::params::{params, thread_index, gravity}
#import sph::status as st
#import sph::particles::{mass, rho, position, velocity, acceleration}
#import sph::roles::density_gf
#import sph::pairs::pair
#import sph::eos::hydrostatic_q
#import sph::geometry::{sdf, wall_terms}
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(12) var<storage, read_write> rho_next: array<f32>;

// The kicked velocity of particle j, as the integration forms it.
fn kicked(j: u32, dt: f32, relax: f32) -> vec#{DIM}<f32> {
  return (velocity(j) + acceleration(j) * dt) * relax;
}

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let dt = st::f32_word(st::S_DT);
  var relax = 1.0;
#ifdef DAMPING
  if (st::f32_word(st::S_DAMP_LEFT) > 0.0) {
    relax = 1.0 / (1.0 + params.damp_rate * dt);
  }
#endif
  let xi = position(i);
  let vi = kicked(i, dt, relax);
  let rhoi = rho[i];
  let qi = hydrostatic_q(rhoi);
  let g = gravity();
  var flux = 0.0;
  var diffusion = 0.0;
  var ranges = nbrs::ranges(i, xi);
  while (nbrs::next_range(&ranges)) {
    for (var t = ranges.start; t < ranges.end; t++) {
      let p = pair(xi, nbrs::at(i, t));
      let j = p.j;
      if (j == i || p.dist_sq >= params.h_sq) {
        continue;
      }
      let r = p.r;
      let gf = density_gf(sqrt(p.dist_sq));
      flux += mass[j] * dot(vi - kicked(j, dt, relax), r) * gf;
      let rhoj = rho[j];
      let raw = rhoj - rhoi;
      let ex = raw + (qi + hydrostatic_q(rhoj)) * 0.5 * dot(g, r);
#ifdef DISSIPATIVE
      let excess = select(0.0, select(raw, ex, abs(ex) < abs(raw)), ex * raw > 0.0);
#else
      let excess = ex;
#endif
      diffusion -= excess * (mass[j] / rhoj) * p.dist_sq * gf / (p.dist_sq + params.eta_sq);
    }
  }
  var rate = flux + diffusion * params.diffusion;
#ifdef WALLS_DENSITY_MAP
  let e = sdf(xi);
  if (e.phi < params.h) {
    rate += params.rest_density * dot(wall_terms(xi, e).share_grad, vi);
  }
#endif
  var next = rhoi + dt * rate;
  if (!st::finite(next) || next <= 0.0) {
    st::fail(i, st::FAIL_DENSITY);
  }
#ifdef CLAMP_NEGATIVE
  // A clamped law's densities stay in its range
  // (`sph_core::eos::Eos::density_floor`).
  next = max(next, params.rest_density);
#endif
  rho_next[i] = next;
}
