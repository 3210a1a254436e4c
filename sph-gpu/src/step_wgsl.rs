//! The step's shaders, specialised per scene: constants, kernels, enabled
//! force terms and the boundary SDF are baked into the WGSL from the same
//! scene definitions the CPU uses.

use crate::WORKGROUP_SIZE;
use crate::kernels_wgsl;
use crate::layout::PARAMS_WGSL;
use crate::sdf_wgsl::{self, lit};
use sph_core::eos::EosSpec;
use sph_core::scene::{BoundaryModel, PressureForm, Scene, ViscositySpec};

/// Prelude shared by every pass: parameters, constants, kernels, SDF,
/// hashing and the wall model.
fn prelude<const D: usize>(scene: &Scene) -> String {
    let ph = &scene.physics;
    let h = ph.smoothing_length;
    let g: Vec<String> = (0..D).map(|k| lit(ph.gravity[k])).collect();
    let (eos, clamp) = match ph.eos {
        EosSpec::Linear {
            stiffness,
            clamp_negative,
        } => (
            format!("return {} * (rho - RHO0);", lit(stiffness)),
            clamp_negative,
        ),
        EosSpec::Tait {
            sound_speed,
            gamma,
            clamp_negative,
        } => {
            let b = ph.rest_density * sound_speed * sound_speed / gamma;
            (
                format!(
                    "return {} * (pow(rho / RHO0, {}) - 1.0);",
                    lit(b),
                    lit(gamma)
                ),
                clamp_negative,
            )
        }
    };
    let sound = scene.sound_speed();
    let (visc, mu, alpha, beta) = match ph.viscosity {
        ViscositySpec::None | ViscositySpec::Mueller { mu: 0.0 } => (0, 0.0, 0.0, 0.0),
        ViscositySpec::Mueller { mu } => (1, mu, 0.0, 0.0),
        ViscositySpec::Monaghan { alpha, beta } => (2, 0.0, alpha, beta),
    };
    let (wall, pen_k, pen_r, dm_n) = match scene.boundary.model {
        BoundaryModel::None => (0, 0.0, 0.0, 1),
        BoundaryModel::Penalty {
            stiffness,
            particle_radius,
        } => (1, stiffness, particle_radius, 1),
        BoundaryModel::DensityMap { resolution } => (2, 0.0, 0.0, resolution),
    };
    let (guard, margin) = scene
        .boundary
        .guard
        .map_or((false, 0.0), |g| (true, g.margin));
    let speed_limit = scene.speed_limit();
    let stencil = 3u32.pow(D as u32);
    let vis_kernel = if visc == 1 {
        kernels_wgsl::emit::<D>("kv", ph.kernels.viscosity, h)
    } else {
        String::new()
    };
    format!(
        "{PARAMS_WGSL}
const WG: u32 = {WORKGROUP_SIZE}u;
const H: f32 = {h_};
const INV_H: f32 = {inv_h};
const H2: f32 = {h2};
const RHO0: f32 = {rho0};
const GRAVITY: vec{D}<f32> = vec{D}<f32>({g});
const SYMMETRIC: bool = {sym};
const VISC: u32 = {visc}u;
const MU: f32 = {mu};
const ALPHA: f32 = {alpha};
const BETA: f32 = {beta};
const C0: f32 = {c0};
const WALL: u32 = {wall}u;
const PEN_K: f32 = {pen_k};
const PEN_R: f32 = {pen_r};
const DM_N: u32 = {dm_n}u;
const GUARD: bool = {guard};
const MARGIN: f32 = {margin};
const SPEED_LIMIT: f32 = {speed_limit};
const STENCIL: u32 = {stencil}u;
{kd}{kp}{kv}{sdf}
fn eos(rho: f32) -> f32 {{ {eos} }}
fn pressure(rho: f32) -> f32 {{ let p = eos(rho); {clamp_line} }}
fn pos_of(v: vec4<f32>) -> vec{D}<f32> {{ return {pos_args}; }}
fn cell_of(x: vec{D}<f32>) -> vec{D}<i32> {{ return vec{D}<i32>(floor(x * INV_H)); }}
fn bucket_of(c: vec{D}<i32>, mask: u32) -> u32 {{
  var h = 0x9e3779b9u;
  for (var k = 0u; k < {D}u; k++) {{
    h = (h ^ bitcast<u32>(c[k])) * 0x85ebca6bu;
    h = h ^ (h >> 13u);
  }}
  h = h * 0xc2b2ae35u;
  h = h ^ (h >> 16u);
  return h & mask;
}}
fn stencil_offset(k: u32) -> vec{D}<i32> {{
  var o = vec{D}<i32>(0);
  var m = k;
  for (var d = 0u; d < {D}u; d++) {{ o[d] = i32(m % 3u) - 1; m = m / 3u; }}
  return o;
}}
fn finite(x: f32) -> bool {{ return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u; }}
",
        h_ = lit(h),
        inv_h = lit(1.0 / h),
        h2 = lit(h * h),
        rho0 = lit(ph.rest_density),
        g = g.join(", "),
        sym = matches!(ph.pressure_form, PressureForm::Symmetric),
        mu = lit(mu),
        alpha = lit(alpha),
        beta = lit(beta),
        c0 = lit(sound),
        pen_k = lit(pen_k),
        pen_r = lit(pen_r),
        margin = lit(margin),
        speed_limit = lit(speed_limit),
        kd = kernels_wgsl::emit::<D>("kd", ph.kernels.density, h),
        kp = kernels_wgsl::emit::<D>("kp", ph.kernels.pressure, h),
        kv = vis_kernel,
        sdf = sdf_wgsl::emit::<D>(&scene.boundary.geometry),
        clamp_line = if clamp {
            "return max(p, 0.0);"
        } else {
            "return p;"
        },
        pos_args = if D == 2 { "v.xy" } else { "v.xyz" },
    )
}

/// The density-map wall functions (reading `table`), after
/// `sph_boundaries::DensityMap`.
const DENSITY_MAP: &str = "
fn dm_gamma(s: f32) -> f32 {
  let x = s * f32(DM_N);
  let k = min(u32(floor(x)), DM_N - 1u);
  let u = x - f32(k);
  let ds = 1.0 / f32(DM_N);
  let u2 = u * u; let u3 = u2 * u;
  let a = table[k]; let b = table[k + 1u];
  return (2.0 * u3 - 3.0 * u2 + 1.0) * a.x - (u3 - 2.0 * u2 + u) * ds * a.y + (-2.0 * u3 + 3.0 * u2) * b.x - (u3 - u2) * ds * b.y;
}
fn dm_fraction(phi: f32) -> f32 {
  let s = phi * INV_H;
  if (s >= 1.0) { return 0.0; }
  if (s <= -1.0) { return 1.0; }
  if (s >= 0.0) { return dm_gamma(s); }
  return 1.0 - dm_gamma(-s);
}
fn dm_dfraction(phi: f32) -> f32 {
  let s = abs(phi) * INV_H;
  if (s >= 1.0) { return 0.0; }
  let x = s * f32(DM_N);
  let k = min(u32(floor(x)), DM_N - 1u);
  let u = x - f32(k);
  return -(table[k].y * (1.0 - u) + table[k + 1u].y * u) * INV_H;
}
";

/// WGSL of one pass (`hash`, `scatter`, `density`, `forces`, `integrate`).
pub fn pass<const D: usize>(scene: &Scene, name: &str) -> String {
    let p = prelude::<D>(scene);
    let header = "@compute @workgroup_size(WG)\nfn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {\n  let i = gid.x + gid.y * nw.x * WG;\n  if (i >= params.n) { return; }\n";
    // Iterates the neighbours j of particle i (at xi) over the 3^D stencil,
    // visiting each bucket once; `BODY` sees j, xj, r (= xi - xj), d2.
    let neighbours = |body: &str| {
        format!(
            "  let ci = cell_of(xi);\n  var seen: array<u32, 27>;\n  var nseen = 0u;\n  for (var k = 0u; k < STENCIL; k++) {{\n    let b = bucket_of(ci + stencil_offset(k), params.mask);\n    var dup = false;\n    for (var s = 0u; s < nseen; s++) {{ if (seen[s] == b) {{ dup = true; }} }}\n    if (dup) {{ continue; }}\n    seen[nseen] = b;\n    nseen++;\n    for (var t = offsets[b]; t < offsets[b + 1u]; t++) {{\n      let j = sorted[t];\n      let xj = pos_of(pos[j]);\n      let r = xi - xj;\n      let d2 = dot(r, r);\n      if (d2 >= H2) {{ continue; }}\n{body}\n    }}\n  }}\n"
        )
    };
    match name {
        "hash" => format!(
            "{p}@group(0) @binding(0) var<uniform> params: Params;\n@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;\n@group(0) @binding(2) var<storage, read_write> bucket: array<u32>;\n@group(0) @binding(3) var<storage, read_write> counts: array<atomic<u32>>;\n{header}  let b = bucket_of(cell_of(pos_of(pos[i])), params.mask);\n  bucket[i] = b;\n  atomicAdd(&counts[b], 1u);\n}}\n"
        ),
        "scatter" => format!(
            "{p}@group(0) @binding(0) var<uniform> params: Params;\n@group(0) @binding(1) var<storage, read> bucket: array<u32>;\n@group(0) @binding(2) var<storage, read> offsets: array<u32>;\n@group(0) @binding(3) var<storage, read_write> cursor: array<atomic<u32>>;\n@group(0) @binding(4) var<storage, read_write> sorted: array<u32>;\n{header}  let b = bucket[i];\n  sorted[offsets[b] + atomicAdd(&cursor[b], 1u)] = i;\n}}\n"
        ),
        "density" => format!(
            "{p}@group(0) @binding(0) var<uniform> params: Params;\n@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;\n@group(0) @binding(2) var<storage, read> mass: array<f32>;\n@group(0) @binding(3) var<storage, read> offsets: array<u32>;\n@group(0) @binding(4) var<storage, read> sorted: array<u32>;\n@group(0) @binding(5) var<storage, read> table: array<vec2<f32>>;\n@group(0) @binding(6) var<storage, read_write> rho: array<f32>;\n@group(0) @binding(7) var<storage, read_write> prs: array<f32>;\n@group(0) @binding(8) var<storage, read_write> status: array<atomic<u32>>;\n{DENSITY_MAP}{header}  let xi = pos_of(pos[i]);\n  var sum = 0.0;\n  var count = 0u;\n{loop}  if (WALL == 2u) {{ sum += RHO0 * dm_fraction(sdf(xi).phi); }}\n  rho[i] = sum;\n  prs[i] = pressure(sum);\n  atomicMax(&status[4], count);\n  atomicMin(&status[5], count);\n  atomicAdd(&status[6], count);\n  atomicMax(&status[3], bitcast<u32>(abs(sum - RHO0) / RHO0));\n  if (!finite(sum) || sum <= 0.0) {{ atomicMin(&status[1], i * 4u + 3u); }}\n}}\n",
            loop = neighbours("      sum += mass[j] * kd_w(sqrt(d2));\n      count++;")
        ),
        "forces" => format!(
            "{p}@group(0) @binding(0) var<uniform> params: Params;\n@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;\n@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;\n@group(0) @binding(3) var<storage, read> mass: array<f32>;\n@group(0) @binding(4) var<storage, read> rho: array<f32>;\n@group(0) @binding(5) var<storage, read> prs: array<f32>;\n@group(0) @binding(6) var<storage, read> offsets: array<u32>;\n@group(0) @binding(7) var<storage, read> sorted: array<u32>;\n@group(0) @binding(8) var<storage, read> table: array<vec2<f32>>;\n@group(0) @binding(9) var<storage, read_write> acc: array<vec4<f32>>;\n@group(0) @binding(10) var<storage, read_write> status: array<atomic<u32>>;\n{DENSITY_MAP}{header}  let xi = pos_of(pos[i]);\n  let vi = pos_of(vel[i]);\n  let rhoi = rho[i];\n  let pi = prs[i];\n  let pr2i = pi / (rhoi * rhoi);\n  var sum_p = vec{D}<f32>(0.0);\n  var sum_v = vec{D}<f32>(0.0);\n{loop}  var a: vec{D}<f32>;\n  if (SYMMETRIC) {{ a = -sum_p; }} else {{ a = sum_p * (-0.5 / rhoi); }}\n  if (VISC == 1u) {{ a += sum_v * (MU / rhoi); }}\n  if (VISC == 2u) {{ a += sum_v; }}\n  a += GRAVITY;\n  if (WALL != 0u) {{\n    let e = sdf(xi);\n    if (WALL == 1u && e.phi < PEN_R) {{ a += e.grad * (PEN_K * (PEN_R - e.phi)); }}\n    if (WALL == 2u && e.phi < H) {{\n      let pw = max(pi, 0.0);\n      var f: f32;\n      if (SYMMETRIC) {{ f = (pw / (rhoi * rhoi) + pw / (RHO0 * RHO0)) * RHO0; }} else {{ f = pw / rhoi; }}\n      a += e.grad * (-f * dm_dfraction(e.phi));\n    }}\n  }}\n  var o = vec4<f32>(0.0);\n  for (var k = 0u; k < {D}u; k++) {{ o[k] = a[k]; }}\n  acc[i] = o;\n  atomicMax(&status[7], bitcast<u32>(length(a)));\n}}\n",
            loop = neighbours(&format!(
                "      if (j == i) {{ continue; }}\n      let d = sqrt(d2);\n      let gf = kp_gf(d);\n      let rhoj = rho[j];\n      if (SYMMETRIC) {{ sum_p += r * (mass[j] * (pr2i + prs[j] / (rhoj * rhoj)) * gf); }}\n      else {{ sum_p += r * ((pi + prs[j]) * (mass[j] / rhoj) * gf); }}\n{}",
                match ph_visc(scene) {
                    1 => "      sum_v += (pos_of(vel[j]) - vi) * (mass[j] / rhoj * kv_lap(d));",
                    2 => "      let vr = min(dot(vi - pos_of(vel[j]), r), 0.0);\n      let rho_bar = (rhoi + rhoj) * 0.5;\n      let inv = 1.0 / ((d2 + 0.01 * H * H) * rho_bar);\n      let mu = H * vr * rho_bar * inv;\n      let pij = H * vr * inv * (BETA * mu - ALPHA * C0);\n      sum_v -= r * (mass[j] * pij * gf);",
                    _ => "",
                }
            ))
        ),
        _ => format!(
            "{p}@group(0) @binding(0) var<uniform> params: Params;\n@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;\n@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;\n@group(0) @binding(3) var<storage, read> acc: array<vec4<f32>>;\n@group(0) @binding(4) var<storage, read_write> pos_out: array<vec4<f32>>;\n@group(0) @binding(5) var<storage, read_write> vel_out: array<vec4<f32>>;\n@group(0) @binding(6) var<storage, read_write> status: array<atomic<u32>>;\n{header}  var v = pos_of(vel[i]) + pos_of(acc[i]) * params.dt;\n  var x = pos_of(pos[i]) + v * params.dt;\n  if (GUARD) {{\n    var e = sdf(x);\n    if (e.phi < MARGIN) {{\n      atomicAdd(&status[0], 1u);\n      for (var it = 0u; it < 4u; it++) {{\n        x += e.grad * (MARGIN - e.phi);\n        e = sdf(x);\n        if (e.phi >= MARGIN) {{ break; }}\n      }}\n      let vn = dot(v, e.grad);\n      if (vn < 0.0) {{ v -= e.grad * vn; }}\n    }}\n  }}\n  var ok_x = true;\n  for (var k = 0u; k < {D}u; k++) {{ ok_x = ok_x && finite(x[k]); }}\n  let speed = length(v);\n  if (!ok_x) {{ atomicMin(&status[1], i * 4u + 1u); }}\n  else if (!finite(speed) || speed > SPEED_LIMIT) {{ atomicMin(&status[1], i * 4u + 2u); }}\n  atomicMax(&status[2], bitcast<u32>(speed));\n  var px = vec4<f32>(0.0);\n  var pv = vec4<f32>(0.0);\n  for (var k = 0u; k < {D}u; k++) {{ px[k] = x[k]; pv[k] = v[k]; }}\n  pos_out[i] = px;\n  vel_out[i] = pv;\n}}\n"
        ),
    }
}

fn ph_visc(scene: &Scene) -> u32 {
    match scene.physics.viscosity {
        ViscositySpec::None | ViscositySpec::Mueller { mu: 0.0 } => 0,
        ViscositySpec::Mueller { .. } => 1,
        ViscositySpec::Monaghan { .. } => 2,
    }
}
