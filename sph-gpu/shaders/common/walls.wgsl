// The density-map walls' terms per face (`sph_boundaries::wall_terms` and
// `wall_friction`): the generated `sph::geometry` folds these over the
// faces of the scene's container.
#define_import_path sph::walls

#import sph::params::{params, gravity}
#import sph::density_map

// The walls' share of one particle's kernel and the hydrostatic wall term,
// accumulated face by face: the fluid shares multiply (exact for one wall,
// within 2e-3 of quadrature in a corner); overlapping faces' hydrostatic
// terms are weighted by prod (1 - Gamma_l / 2).
struct WallTerms {
  share: f32,
  share_grad: vec#{DIM}<f32>,
  hydro_n: vec#{DIM}<f32>,
  hydro_t: vec#{DIM}<f32>,
  weight: f32,
}

fn wall_terms_start() -> WallTerms {
  return WallTerms(1.0, vec#{DIM}<f32>(0.0), vec#{DIM}<f32>(0.0), vec#{DIM}<f32>(0.0), 1.0);
}

// Adds the face at distance phi with unit normal n (into the fluid).
fn wall_face(acc: WallTerms, phi: f32, n: vec#{DIM}<f32>) -> WallTerms {
  if (phi >= params.h) {
    return acc;
  }
  let gamma = density_map::fraction(phi);
  let fk = 1.0 - gamma;
  let gk = n * (-density_map::dfraction(phi));
  let wk = 1.0 - 0.5 * gamma;
  let m = density_map::moments(phi);
  let g = gravity();
  let gn = dot(g, n);
  let gt = g - n * gn;
  return WallTerms(
    acc.share * fk,
    acc.share_grad * fk + gk * acc.share,
    acc.hydro_n + n * (min(gn, 0.0) * m.x) / wk,
    acc.hydro_t + gt * m.y / wk,
    acc.weight * wk,
  );
}

// The accumulated faces as the walls' terms: the solid's share, its
// gradient and the weighted hydrostatic terms.
fn wall_terms_finish(a: WallTerms) -> WallTerms {
  return WallTerms(1.0 - a.share, -a.share_grad, a.hydro_n * a.weight, a.hydro_t * a.weight, 1.0);
}

// The walls' shear stress on a particle moving with `v`, accumulated face
// by face.
struct Friction {
  v: vec#{DIM}<f32>,
  a: vec#{DIM}<f32>,
}

fn friction_start(v: vec#{DIM}<f32>) -> Friction {
  return Friction(v, vec#{DIM}<f32>(0.0));
}

// Spalding's (1961) kinematic wall stress from the distance and the
// velocity along the face, weighted by 2 |dGamma / dphi| (which sums to 1
// over a column of layers).
fn friction_face(acc: Friction, phi: f32, n: vec#{DIM}<f32>) -> Friction {
  if (phi >= params.h) {
    return acc;
  }
  let y = max(phi, params.fr_ymin);
  let ut = acc.v - n * dot(n, acc.v);
  let up = u_plus(length(ut) * y / params.fr_nu);
  var enhancement = 1.0;
  if (up > 0.0) {
    enhancement = y_plus(up) / up;
  }
  let weight = -2.0 * density_map::dfraction(phi);
  return Friction(acc.v, acc.a + ut * (-(params.fr_nu / y) * enhancement * weight));
}

// The walls' share of Morris et al.'s viscosity on a particle moving with
// `v` (`sph_boundaries::wall_no_slip`): S(phi) times v less the face's
// velocity, summed face by face.
struct NoSlip {
  v: vec#{DIM}<f32>,
  sum: vec#{DIM}<f32>,
}

fn no_slip_start(v: vec#{DIM}<f32>) -> NoSlip {
  return NoSlip(v, vec#{DIM}<f32>(0.0));
}

// The velocity of the face of normal n: a moving wall's where n is its
// normal (`MorrisNoSlip::wall_velocity`), else at rest.
fn wall_velocity(n: vec#{DIM}<f32>) -> vec#{DIM}<f32> {
#if DIM == 2
  let m0 = params.mov_na.xy;
  let m1 = params.mov_nb.xy;
  let v0 = params.mov_va.xy;
  let v1 = params.mov_vb.xy;
#else
  let m0 = params.mov_na.xyz;
  let m1 = params.mov_nb.xyz;
  let v0 = params.mov_va.xyz;
  let v1 = params.mov_vb.xyz;
#endif
  let close = 1.0 - 1e-6;
  if (dot(m0, n) > close) { return v0; }
  if (dot(m1, n) > close) { return v1; }
  return vec#{DIM}<f32>(0.0);
}

fn no_slip_face(acc: NoSlip, phi: f32, n: vec#{DIM}<f32>) -> NoSlip {
  if (phi >= params.h) {
    return acc;
  }
  return NoSlip(acc.v, acc.sum + (acc.v - wall_velocity(n)) * density_map::no_slip_share(phi));
}

// Spalding's law (`sph_boundaries::{y_plus, u_plus}`): the same constants
// (a test compares them with the host's), the same Newton iteration for u+
// from the same start, count and stopping rule.
const KAPPA: f32 = 0.4;
const B: f32 = 5.5;
// e^(-kappa B).
const E: f32 = 0.11080315836233387;
const NEWTON_ITERATIONS: u32 = 10u;

// e^k - 1 - k - k^2/2 - k^3/6, by its series below k = 1 (f32 loses every
// digit of the difference there).
fn excess(k: f32) -> f32 {
  if (k < 1.0) {
    var s = 1.0;
    for (var n = 11u; n >= 5u; n--) {
      s = 1.0 + k * s / f32(n);
    }
    let k2 = k * k;
    return k2 * k2 * s / 24.0;
  }
  return exp(k) - 1.0 - k - k * k * 0.5 - k * k * k * (1.0 / 6.0);
}

// (y+, the excess it contains) at u+.
fn y_plus_and_excess(u: f32) -> vec2<f32> {
  let ex = excess(KAPPA * u);
  return vec2<f32>(u + E * ex, ex);
}

fn y_plus(u: f32) -> f32 {
  return y_plus_and_excess(u).x;
}

// u+ solving u+ y+(u+) = u y / nu by Newton's method from a start above
// the root.
fn u_plus(re: f32) -> f32 {
  if (re <= 0.0) {
    return 0.0;
  }
  let root = sqrt(re);
  let lg = log(re) / KAPPA + B;
  var u = select(root, lg, lg > 1.0 && lg < root);
  for (var it = 0u; it < NEWTON_ITERATIONS; it++) {
    let k = KAPPA * u;
    let ye = y_plus_and_excess(u);
    let y = ye.x;
    let dy = 1.0 + E * KAPPA * (ye.y + k * k * k * (1.0 / 6.0));
    let step = (u * y - re) / (y + u * dy);
    if (!(step > 0.0)) {
      break;
    }
    u -= step;
  }
  return u;
}
