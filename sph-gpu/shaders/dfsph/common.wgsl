// DFSPH on the device (`sph_cpu::scheme::dfsph`): the constants its
// passes share and the pair gradient every neighbour sum reads. The
// unknown is each particle's stiffness kappa_i = p_i / rho_i^2; the
// pressure acceleration -(G kappa)_i = -sum_j m_j (kappa_i + kappa_j)
// grad W_ij - 2 kappa_i rho0 grad Gamma_i, the density rate (D u)_i =
// sum_j m_j (u_i - u_j) . grad W_ij + 2 rho0 grad Gamma_i . u_i (the wall
// mirrors the particle, `dfsph::operator::WALL_MIRROR`), both with the
// density kernel's gradient.
#define_import_path sph::dfsph

#import sph::params::params
#import sph::status as st
#import sph::reduce::wg_sum
#import sph::roles::density_gf

// How many times the density-map wall counts in the solves' force and
// density rate (`dfsph::operator::WALL_MIRROR`).
const WALL_MIRROR: f32 = 2.0;
// Below this share of the rest density a particle is short of neighbours
// and takes no part in the divergence solve (`dfsph::SPARSE`).
const SPARSE: f32 = 0.9;
// The Jacobi relaxation is RELAXATION / lambda_max, at most MAX_OMEGA
// (`dfsph::RELAXATION`, `dfsph::MAX_OMEGA`).
const RELAXATION: f32 = 1.8;
const MAX_OMEGA: f32 = RELAXATION;
// The share of the carried stiffnesses a solve starts from where its
// source compresses (`dfsph::WARM_START`).
const WARM_START: f32 = 0.5;
// The Chebyshev semi-iteration's spectral radius and the recurrence steps
// after which its weight is settled (`dfsph::CHEBYSHEV_RHO`,
// `dfsph::CHEBYSHEV_STEPS`).
const CHEBYSHEV_RHO: f32 = 0.95;
const CHEBYSHEV_STEPS: u32 = 64u;

// The Chebyshev weight of Jacobi iteration k (0-based) of a solve
// (`dfsph::chebyshev_weight`).
fn chebyshev_weight(k: u32) -> f32 {
  if (k == 0u) {
    return 1.0;
  }
  let rho2 = CHEBYSHEV_RHO * CHEBYSHEV_RHO;
  var w = 2.0 / (2.0 - rho2);
  for (var s = 1u; s < min(k, CHEBYSHEV_STEPS); s++) {
    w = 4.0 / (4.0 - rho2 * w);
  }
  return w;
}

// Iterations in a row of a rising error after which the relaxation is
// halved (`dfsph::RISES`).
const RISES: u32 = 10u;
// An iterate whose error is this many times the solve's best restarts the
// solve from the best (`dfsph::GROWN`).
const GROWN: f32 = 10.0;

// grad W_ij of the pair at displacement r (x_i - x_j), squared length
// dist_sq (below h^2).
fn grad_w(r: vec#{DIM}<f32>, dist_sq: f32) -> vec#{DIM}<f32> {
  return r * density_gf(sqrt(dist_sq));
}

// The relaxation of the eigenvalue estimate lambda (0 before one).
fn omega_of(lambda: f32) -> f32 {
  if (lambda > 0.0) {
    return min(RELAXATION / lambda, MAX_OMEGA);
  }
  return MAX_OMEGA;
}

// One workgroup's share of a solve's start (`dfsph::start`): the cold
// start's error into S_DF_COLD, and S_DF_ANY where a carried stiffness is
// nonzero. Every thread of the workgroup calls it.
fn record_start(lid: u32, cold: f32, carried_nonzero: bool) {
  let csum = wg_sum(lid, st::error_word(cold));
  let asum = wg_sum(lid, select(0u, 1u, carried_nonzero));
  if (lid == 0u) {
    st::add_wide(st::S_DF_COLD, csum);
    if (asum > 0u) {
      st::set_word(st::S_DF_ANY, 1u);
    }
  }
}
