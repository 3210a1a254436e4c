// The smoothing kernels of `sph_core::kernels`, as sigma_D / h^D f(r / h):
// W (`_w`), (1/r) dW/dr (`_gf`, so that grad W = r gf) and the Laplacian
// (`_lap`) where the kernel has one. `k` = (h, 1/h, sigma/h^D,
// sigma/h^(D+2)), formed on the host in f64 from `sph_core::constants`.
#define_import_path sph::kernels

const DIMS: f32 = f32(#{DIM});

// q = r / h inside the support, or -1 at and beyond it (tested on r itself,
// as the CPU does, so that W(h) is exactly 0 whatever the rounding of q).
fn inside(r: f32, k: vec4<f32>) -> f32 {
  let q = r * k.y;
  if (r >= k.x || q >= 1.0) {
    return -1.0;
  }
  return q;
}

fn spiky_w(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  let a = 1.0 - q;
  return k.z * a * a * a;
}

fn spiky_gf(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q <= 0.0) { return 0.0; }
  let a = 1.0 - q;
  return -3.0 * k.w * a * a / q;
}

fn poly6_w(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  let a = 1.0 - q * q;
  return k.z * a * a * a;
}

fn poly6_gf(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  let a = 1.0 - q * q;
  return -6.0 * k.w * a * a;
}

fn poly6_lap(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  let a = 1.0 - q * q;
  return k.w * (-6.0 * DIMS * a * a + 24.0 * q * q * a);
}

// Mueller's viscosity kernel: W is singular at r = 0 and held at the CPU's
// floor q = 1e-6 (only the Laplacian enters the forces).
fn viscosity_w(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  let z = max(q, 1e-6);
#if DIM == 2
  return k.z * max(z * z / 4.0 - z * z * z / 9.0 - 5.0 / 36.0 - log(z) / 6.0, 0.0);
#else
  return k.z * max(-z * z * z / 2.0 + z * z + 1.0 / (2.0 * z) - 1.0, 0.0);
#endif
}

fn viscosity_gf(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q <= 0.0) { return 0.0; }
  let z = max(q, 1e-6);
#if DIM == 2
  return k.w * min(z / 2.0 - z * z / 3.0 - 1.0 / (6.0 * z), 0.0) / q;
#else
  return k.w * min(-1.5 * z * z + 2.0 * z - 1.0 / (2.0 * z * z), 0.0) / q;
#endif
}

fn viscosity_lap(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
#if DIM == 2
  return k.w * (1.0 - q);
#else
  return k.w * 6.0 * (1.0 - q);
#endif
}

fn cubic_spline_w(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  if (q <= 0.5) {
    return k.z * (6.0 * (q * q * q - q * q) + 1.0);
  }
  let a = 1.0 - q;
  return k.z * 2.0 * a * a * a;
}

fn cubic_spline_gf(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  if (q <= 0.5) {
    return k.w * 6.0 * (3.0 * q - 2.0);
  }
  let a = 1.0 - q;
  return -k.w * 6.0 * a * a / q;
}

fn cubic_spline_lap(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  if (q <= 0.5) {
    return k.w * (36.0 * q - 12.0 + (DIMS - 1.0) * (18.0 * q - 12.0));
  }
  let a = 1.0 - q;
  return k.w * (12.0 * a - (DIMS - 1.0) * 6.0 * a * a / q);
}

fn wendland_c2_w(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  let a = 1.0 - q;
  let a2 = a * a;
  return k.z * a2 * a2 * (1.0 + 4.0 * q);
}

fn wendland_c2_gf(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  let a = 1.0 - q;
  return -k.w * 20.0 * a * a * a;
}

fn wendland_c2_lap(r: f32, k: vec4<f32>) -> f32 {
  let q = inside(r, k);
  if (q < 0.0) { return 0.0; }
  let a = 1.0 - q;
  return k.w * (-20.0 * a * a * (1.0 - 4.0 * q) - (DIMS - 1.0) * 20.0 * a * a * a);
}
