// The force terms (`sph_cpu::physics`), each a function of one pair or one
// particle; the forces pass adds each with one line. Shader defs:
// PRESSURE_SYMMETRIC (else the seed form), VISCOSITY_MUELLER,
// VISCOSITY_MORRIS or VISCOSITY_MONAGHAN.
#define_import_path sph::terms

#import sph::params::params
#import sph::roles
#import sph::particles::{mass, rho, prs, velocity}
#import sph::sdf::SdfEval
#import sph::walls::WallTerms

// Pair (i, j)'s share of the pressure sum, without the form's factor:
// seed form (Mueller et al. 2003) (p_i + p_j) m_j / rho_j grad W_ij,
// symmetric form (Monaghan 1992) m_j (p_i / rho_i^2 + p_j / rho_j^2)
// grad W_ij, grad W_ij = r gf.
fn pressure_pair(i: u32, j: u32, r: vec#{DIM}<f32>, gf: f32, pi: f32, pr2i: f32) -> vec#{DIM}<f32> {
  let rhoj = rho[j];
#ifdef PRESSURE_SYMMETRIC
  return r * (mass[j] * (pr2i + prs[j] / (rhoj * rhoj)) * gf);
#else
  return r * ((pi + prs[j]) * (mass[j] / rhoj) * gf);
#endif
}

fn pressure_acceleration(sum: vec#{DIM}<f32>, rhoi: f32) -> vec#{DIM}<f32> {
#ifdef PRESSURE_SYMMETRIC
  return -sum;
#else
  return sum * (-0.5 / rhoi);
#endif
}

// Pair (i, j)'s share of the viscosity sum: Mueller et al. (2003)
// (v_j - v_i) m_j / rho_j lap W_ij; Morris, Fox & Zhu (1997) m_j (rho_i +
// rho_j) / (rho_i rho_j) r^2 gf / (r^2 + eta^2) (v_i - v_j), eta^2 =
// MORRIS_ETA2 h^2 (`params.morris_eta_sq`); or Monaghan's
// (1992) -m_j Pi_ij grad W_ij.
fn viscosity_pair(
  i: u32,
  j: u32,
  r: vec#{DIM}<f32>,
  dist_sq: f32,
  d: f32,
  gf: f32,
  vi: vec#{DIM}<f32>,
  rhoi: f32,
) -> vec#{DIM}<f32> {
  let rhoj = rho[j];
#ifdef VISCOSITY_MUELLER
  return (velocity(j) - vi) * (mass[j] / rhoj * roles::viscosity_lap(d));
#else ifdef VISCOSITY_MORRIS
  let w = mass[j] * (rhoi + rhoj) / (rhoi * rhoj) * dist_sq * gf / (dist_sq + params.morris_eta_sq);
  return (vi - velocity(j)) * w;
#else ifdef VISCOSITY_MONAGHAN
  let vr = min(dot(vi - velocity(j), r), 0.0);
  let rho_bar = (rhoi + rhoj) * 0.5;
  let inv = 1.0 / ((dist_sq + 0.01 * params.h * params.h) * rho_bar);
  let mu = params.h * vr * rho_bar * inv;
  let pij = params.h * vr * inv * (params.beta * mu - params.alpha * params.sound_speed);
  return -(r * (mass[j] * pij * gf));
#else
  return vec#{DIM}<f32>(0.0);
#endif
}

fn viscosity_acceleration(sum: vec#{DIM}<f32>, rhoi: f32) -> vec#{DIM}<f32> {
#ifdef VISCOSITY_MUELLER
  return sum * (params.mu / rhoi);
#else ifdef VISCOSITY_MORRIS
  return sum * params.mu;
#else
  return sum;
#endif
}

// The seed's penalty force k_s (r - phi) grad phi within r of a wall.
fn penalty_acceleration(e: SdfEval) -> vec#{DIM}<f32> {
  if (e.phi >= params.pen_r) {
    return vec#{DIM}<f32>(0.0);
  }
  return e.grad * (params.pen_k * (params.pen_r - e.phi));
}

// The density-map walls' pressure force: the wall as rest-density fluid at
// the particle's own pressure (clamped at zero: a wall pushes, never
// pulls), plus the hydrostatic wall pressure (its tangential part scaled
// by p / (rho0 |g| h) near a free surface).
fn wall_pressure_acceleration(wt: WallTerms, pi: f32, rhoi: f32) -> vec#{DIM}<f32> {
  let pw = max(pi, 0.0);
#ifdef PRESSURE_SYMMETRIC
  let f = (pw / (rhoi * rhoi) + pw / (params.rest_density * params.rest_density)) * params.rest_density;
#else
  let f = pw / rhoi;
#endif
  return wt.share_grad * (-f) + wall_hydrostatic_acceleration(wt, pi, rhoi);
}

// The density-map walls' hydrostatic wall pressure (Adami, Hu & Adams
// 2012): the part of the wall's pressure force beyond the particle's own
// pressure, its tangential part scaled by p / (rho0 |g| h) near a free
// surface (`Walls::hydrostatic_acceleration`).
fn wall_hydrostatic_acceleration(wt: WallTerms, pi: f32, rhoi: f32) -> vec#{DIM}<f32> {
  let j = wt.hydro_n + wt.hydro_t * min(max(pi, 0.0) / params.surface_p, 1.0);
#ifdef PRESSURE_SYMMETRIC
  return j;
#else
  return j * (params.rest_density / (2.0 * rhoi));
#endif
}
