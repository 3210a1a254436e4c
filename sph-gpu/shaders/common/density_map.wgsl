// Koschier & Bender's (2017) density map (`sph_boundaries::DensityMap`):
// the solid's share of the kernel as a function of the wall distance,
// tabulated once on the host (Gamma, -dGamma/ds, the normal and tangential
// hydrostatic moments at s = k / dm_n, s = phi / h), interpolated here as
// the CPU interpolates it.
#define_import_path sph::density_map

#import sph::params::params

@group(0) @binding(2) var<storage, read> table: array<vec4<f32>>;

// Gamma(s) for s in [0, 1]: cubic Hermite from the samples and slopes.
fn gamma(s: f32) -> f32 {
  let n = params.dm_n;
  let x = s * f32(n);
  let k = min(u32(floor(x)), n - 1u);
  let u = x - f32(k);
  let ds = 1.0 / f32(n);
  let u2 = u * u;
  let u3 = u2 * u;
  let a = table[k];
  let b = table[k + 1u];
  return (2.0 * u3 - 3.0 * u2 + 1.0) * a.x - (u3 - 2.0 * u2 + u) * ds * a.y
    + (-2.0 * u3 + 3.0 * u2) * b.x - (u3 - u2) * ds * b.y;
}

// The solid's share of the kernel at signed wall distance phi.
fn fraction(phi: f32) -> f32 {
  let s = phi * params.inv_h;
  if (s >= 1.0) { return 0.0; }
  if (s <= -1.0) { return 1.0; }
  if (s >= 0.0) { return gamma(s); }
  return 1.0 - gamma(-s);
}

// The hydrostatic moments (normal, tangential), linearly interpolated.
fn moments(phi: f32) -> vec2<f32> {
  let s = phi * params.inv_h;
  if (s >= 1.0) { return vec2<f32>(0.0); }
  if (s <= -1.0) { return vec2<f32>(-1.0); }
  let n = params.dm_n;
  let x = abs(s) * f32(n);
  let k = min(u32(floor(x)), n - 1u);
  let u = x - f32(k);
  let m = table[k].zw * (1.0 - u) + table[k + 1u].zw * u;
  if (s >= 0.0) { return m; }
  return vec2<f32>(-1.0) - m;
}

// d fraction / d phi.
fn dfraction(phi: f32) -> f32 {
  let s = abs(phi) * params.inv_h;
  if (s >= 1.0) { return 0.0; }
  let n = params.dm_n;
  let x = s * f32(n);
  let k = min(u32(floor(x)), n - 1u);
  let u = x - f32(k);
  return -(table[k].y * (1.0 - u) + table[k + 1u].y * u) * params.inv_h;
}

// The walls' share of Morris et al.'s viscosity, S(phi) (no-slip walls,
// `sph_boundaries::MorrisNoSlip::share`): the table's x after the map's
// dm_n + 1 samples, linear, its wall value inside the wall.
fn no_slip_share(phi: f32) -> f32 {
  let s = max(phi * params.inv_h, 0.0);
  if (s >= 1.0) { return 0.0; }
  let n = params.dm_n;
  let x = s * f32(n);
  let k = min(u32(floor(x)), n - 1u);
  let u = x - f32(k);
  let base = n + 1u;
  return table[base + k].x * (1.0 - u) + table[base + k + 1u].x * u;
}
