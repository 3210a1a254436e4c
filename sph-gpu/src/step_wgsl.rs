//! The step's shaders, specialised per scene: constants, kernels, enabled
//! force terms and the boundary SDF are baked into the WGSL from the same
//! scene definitions the CPU uses.

use crate::WORKGROUP_SIZE;
use crate::kernels_wgsl;
use crate::layout::PARAMS_WGSL;
use crate::passes::{self, NeighbourMode, Pass};
use crate::sdf_wgsl::{self, lit};
use crate::status;
use sph_core::eos::EosSpec;
use sph_core::scene::{BoundaryModel, PressureForm, Scene, TimeStep, ViscositySpec};

/// Prelude shared by every pass: parameters, constants, kernels, SDF,
/// hashing and the wall model.
fn prelude<const D: usize>(scene: &Scene) -> String {
    let ph = &scene.physics;
    let h = ph.smoothing_length;
    let g: Vec<String> = (0..D).map(|k| lit(ph.gravity[k])).collect();
    let (eos, clamp, drho_dp) = match ph.eos {
        EosSpec::Linear {
            stiffness,
            clamp_negative,
        } => (
            format!("return {} * (rho - RHO0);", lit(stiffness)),
            clamp_negative,
            format!("return {};", lit(1.0 / stiffness)),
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
                format!(
                    "return pow(RHO0 / rho, {}) * {};",
                    lit(gamma - 1.0),
                    lit(1.0 / (sound_speed * sound_speed))
                ),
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
        BoundaryModel::DensityMap { resolution, .. } => (2, 0.0, 0.0, resolution),
    };
    let (guard, margin) = scene
        .boundary
        .guard
        .map_or((false, 0.0), |g| (true, g.margin));
    let speed_limit = scene.speed_limit();
    let (cfl, dt_fixed, lv, lf, lnu, dt_min, dt_max) = match scene.time.step {
        TimeStep::Fixed { dt } => (false, dt, 0.0, 0.0, 0.0, dt, dt),
        TimeStep::Cfl {
            lambda_v,
            lambda_f,
            lambda_nu,
            dt_min,
            dt_max,
        } => (true, dt_max, lambda_v, lambda_f, lambda_nu, dt_min, dt_max),
    };
    let stencil = 3u32.pow(D as u32);
    let diffusion = scene.density_diffusion();
    let friction = scene.wall_friction();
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
const CFL: bool = {cfl};
const DT_FIXED: f32 = {dt_fixed};
const LAMBDA_V: f32 = {lv};
const LAMBDA_F: f32 = {lf};
const LAMBDA_NU: f32 = {lnu};
const DT_MIN: f32 = {dt_min};
const DT_MAX: f32 = {dt_max};
const NU: f32 = {nu};
const DAMPING: bool = {damping};
const SURFACE_P: f32 = {surface_p};
const DAMP_RATE: f32 = {damp_rate};
const CONTINUITY: bool = {continuity};
const DIFFUSION: f32 = {diffusion};
const ETA2: f32 = {eta2};
const DISSIPATIVE: bool = {dissipative};
const FR_NU: f32 = {fr_nu};
const FR_YMIN: f32 = {fr_ymin};
{kd}{kp}{kv}{sdf}
fn eos(rho: f32) -> f32 {{ {eos} }}
fn pressure(rho: f32) -> f32 {{ let p = eos(rho); {clamp_line} }}
fn drho_dp(rho: f32) -> f32 {{ {drho_dp} }}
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
        dt_fixed = lit(dt_fixed),
        lv = lit(lv),
        lf = lit(lf),
        lnu = lit(lnu),
        dt_min = lit(dt_min),
        dt_max = lit(dt_max),
        nu = lit(scene.kinematic_viscosity()),
        damping = ph.damping.is_some(),
        surface_p = lit(scene.surface_pressure().max(f64::from(f32::MIN_POSITIVE))),
        damp_rate = lit(ph.damping.map_or(0.0, |d| d.rate)),
        continuity = diffusion.is_some(),
        diffusion = lit(diffusion.map_or(0.0, |d| d.0)),
        eta2 = lit(diffusion.map_or(0.0, |d| d.1)),
        dissipative = scene.dissipative_diffusion(),
        fr_nu = lit(friction.map_or(1.0, |f| f.0)),
        fr_ymin = lit(friction.map_or(1.0, |f| f.1)),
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
fn dm_moments(phi: f32) -> vec2<f32> {
  let s = phi * INV_H;
  if (s >= 1.0) { return vec2<f32>(0.0); }
  if (s <= -1.0) { return vec2<f32>(-1.0); }
  let x = abs(s) * f32(DM_N);
  let k = min(u32(floor(x)), DM_N - 1u);
  let u = x - f32(k);
  let m = table[k].zw * (1.0 - u) + table[k + 1u].zw * u;
  if (s >= 0.0) { return m; }
  return vec2<f32>(-1.0) - m;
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

/// Workgroup reductions (the passes reduce per workgroup and touch each
/// status word once per workgroup) and the 64-bit counter.
const REDUCE: &str = "
var<workgroup> red: array<u32, WG>;
fn wg_max(lid: u32, v: u32) -> u32 {
  red[lid] = v;
  workgroupBarrier();
  for (var s = WG / 2u; s > 0u; s = s >> 1u) {
    if (lid < s) { red[lid] = max(red[lid], red[lid + s]); }
    workgroupBarrier();
  }
  let r = red[0];
  workgroupBarrier();
  return r;
}
fn wg_min(lid: u32, v: u32) -> u32 {
  red[lid] = v;
  workgroupBarrier();
  for (var s = WG / 2u; s > 0u; s = s >> 1u) {
    if (lid < s) { red[lid] = min(red[lid], red[lid + s]); }
    workgroupBarrier();
  }
  let r = red[0];
  workgroupBarrier();
  return r;
}
fn wg_sum(lid: u32, v: u32) -> u32 {
  red[lid] = v;
  workgroupBarrier();
  for (var s = WG / 2u; s > 0u; s = s >> 1u) {
    if (lid < s) { red[lid] = red[lid] + red[lid + s]; }
    workgroupBarrier();
  }
  let r = red[0];
  workgroupBarrier();
  return r;
}
fn add64(k: u32, x: u32) {
  let old = atomicAdd(&status[k], x);
  if (old + x < old) { atomicAdd(&status[k + 1u], 1u); }
}
";

/// The neighbour loop of a pass: `body` sees `j`, `xj`, `r` (= xi - xj)
/// and `d2`, for every j within h of `xi` (i itself included).
fn neighbour_loop(mode: NeighbourMode, body: &str) -> String {
    match mode {
        NeighbourMode::Lists => format!(
            "  let nk = min(nbr_count[i], params.cap);\n  for (var k = 0u; k < nk; k++) {{\n    let j = nbr_list[k * params.n + i];\n    let xj = pos_of(pos[j]);\n    let r = xi - xj;\n    let d2 = dot(r, r);\n{body}\n  }}\n"
        ),
        NeighbourMode::OnTheFly => cell_loop(body),
    }
}

/// Iterates the 3^D stencil of cells around `xi`, visiting each bucket once;
/// `body` as in [`neighbour_loop`].
fn cell_loop(body: &str) -> String {
    format!(
        "  let ci = cell_of(xi);\n  var seen: array<u32, 27>;\n  var nseen = 0u;\n  for (var c = 0u; c < STENCIL; c++) {{\n    let b = bucket_of(ci + stencil_offset(c), params.mask);\n    var dup = false;\n    for (var s = 0u; s < nseen; s++) {{ if (seen[s] == b) {{ dup = true; }} }}\n    if (dup) {{ continue; }}\n    seen[nseen] = b;\n    nseen++;\n    for (var t = offsets[b]; t < offsets[b + 1u]; t++) {{\n      let j = sorted[t];\n      let xj = pos_of(pos[j]);\n      let r = xi - xj;\n      let d2 = dot(r, r);\n      if (d2 >= H2) {{ continue; }}\n{body}\n    }}\n  }}\n"
    )
}

/// Neighbour statistics of one particle reduced into the status words
/// (`count` is 0 and `have` false for inactive threads).
const NEIGHBOUR_STATS: &str = "  let nmax = wg_max(lid, count);\n  var nmin_in = 0xffffffffu;\n  if (have) { nmin_in = count; }\n  let nmin = wg_min(lid, nmin_in);\n  let nsum = wg_sum(lid, count);\n  if (lid == 0u) {\n    atomicMax(&status[S_NBR_MAX], nmax);\n    atomicMin(&status[S_NBR_MIN], nmin);\n    add64(S_NBR_SUM, nsum);\n  }\n";

/// WGSL of one pass of the step for `scene`, finding neighbours by `mode`.
pub fn pass<const D: usize>(scene: &Scene, pass: Pass, mode: NeighbourMode) -> String {
    let decl = passes::declarations(&passes::bindings(pass, mode));
    let head = format!("{}{}{decl}", prelude::<D>(scene), status::wgsl());
    // Per-particle passes: `live` says whether thread i has a particle and
    // the batch is still running; passes with reductions keep every thread
    // to the end (barriers need uniform control flow).
    let header = "@compute @workgroup_size(WG)\nfn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>, @builtin(local_invocation_index) lid: u32) {\n  let i = gid.x + gid.y * nw.x * WG;\n  let live = i < params.n && atomicLoad(&status[S_HALT]) == 0u;\n";
    let single = "@compute @workgroup_size(1)\nfn main() {\n  if (atomicLoad(&status[S_HALT]) != 0u) { return; }\n";
    let body = match pass {
        Pass::Begin => format!(
            "{single}  atomicStore(&status[S_PREV_SPEED], atomicLoad(&status[S_MAX_SPEED]));\n  atomicStore(&status[S_MAX_SPEED], 0u);\n  atomicStore(&status[S_FAIL], NO_FAILURE);\n  atomicStore(&status[S_MAX_DERR], 0u);\n  atomicStore(&status[S_NBR_MAX], 0u);\n  atomicStore(&status[S_NBR_MIN], 0xffffffffu);\n  atomicStore(&status[S_NBR_SUM], 0u);\n  atomicStore(&status[S_NBR_SUM + 1u], 0u);\n  atomicStore(&status[S_MAX_ACC], 0u);\n  atomicStore(&status[S_DERR_SUM], 0u);\n  atomicStore(&status[S_DERR_SUM + 1u], 0u);\n  atomicStore(&status[S_LANDED], 0u);\n}}\n"
        ),
        Pass::Hash => format!(
            "{header}  if (!live) {{ return; }}\n  let b = bucket_of(cell_of(pos_of(pos[i])), params.mask);\n  bucket[i] = b;\n  atomicAdd(&counts[b], 1u);\n}}\n"
        ),
        Pass::Scatter => format!(
            "{header}  if (!live) {{ return; }}\n  let b = bucket[i];\n  sorted[offsets[b] + atomicAdd(&cursor[b], 1u)] = i;\n}}\n"
        ),
        Pass::Reorder => format!(
            "{header}  if (!live) {{ return; }}\n  let s = sorted[i];\n  pos_out[i] = pos[s];\n  vel_out[i] = vel[s];\n  mass_out[i] = mass[s];\n  ids_out[i] = ids[s];\n}}\n"
        ),
        Pass::Commit => format!(
            "{header}  if (!live) {{ return; }}\n  pos[i] = pos_in[i];\n  vel[i] = vel_in[i];\n  mass[i] = mass_in[i];\n  ids[i] = ids_in[i];\n  sorted[i] = i;\n}}\n"
        ),
        Pass::Neighbours => format!(
            "{REDUCE}{header}  var count = 0u;\n  let have = live;\n  if (live) {{\n  let xi = pos_of(pos[i]);\n{loop_}  nbr_count[i] = count;\n  }}\n{NEIGHBOUR_STATS}}}\n",
            loop_ = cell_loop(
                "      if (count < params.cap) { nbr_list[count * params.n + i] = j; }\n      count++;"
            )
        ),
        Pass::Density => {
            let (count_line, stats) = match mode {
                NeighbourMode::Lists => ("", ""),
                NeighbourMode::OnTheFly => ("      count++;", NEIGHBOUR_STATS),
            };
            // Continuity density is state (the velocities' w); on the fly the
            // loop still counts the neighbours.
            let sum = if scene.physics.density.is_summation() {
                format!(
                    "{}  if (WALL == 2u) {{ let e = sdf(xi); if (e.phi < H) {{ sum += RHO0 * wall_terms(xi, e).share; }} }}\n",
                    neighbour_loop(
                        mode,
                        &format!("      sum += mass[j] * kd_w(sqrt(d2));\n{count_line}")
                    )
                )
            } else if mode == NeighbourMode::OnTheFly {
                format!("{}  sum = vel[i].w;\n", neighbour_loop(mode, count_line))
            } else {
                "  sum = vel[i].w;\n".to_string()
            };
            format!(
                "{REDUCE}{DENSITY_MAP}{share}{header}  var count = 0u;\n  let have = live;\n  var err = 0.0;\n  if (live) {{\n  let xi = pos_of(pos[i]);\n  var sum = 0.0;\n{sum}  rho[i] = sum;\n  prs[i] = pressure(sum);\n  err = abs(sum - RHO0) / RHO0;\n  if (!finite(sum) || sum <= 0.0) {{ atomicMin(&status[S_FAIL], i * 4u + 3u); err = 1.0; }}\n  }}\n{stats}  let emax = wg_max(lid, bitcast<u32>(err));\n  let esum = wg_sum(lid, u32(min(err, 1.0) * DERR_SCALE));\n  if (lid == 0u) {{\n    atomicMax(&status[S_MAX_DERR], emax);\n    add64(S_DERR_SUM, esum);\n  }}\n}}\n",
                share = sdf_wgsl::emit_wall_terms::<D>(&scene.boundary.geometry)
            )
        }
        Pass::Forces => {
            // The friction's functions and call only where the scene has it.
            let friction_wgsl = if scene.wall_friction().is_some() {
                sdf_wgsl::emit_wall_friction::<D>(&scene.boundary.geometry)
            } else {
                String::new()
            };
            format!(
                "{REDUCE}{DENSITY_MAP}{share}{header}  var amag = 0.0;\n  if (live) {{\n  let xi = pos_of(pos[i]);\n  let vi = pos_of(vel[i]);\n  let rhoi = rho[i];\n  let pi = prs[i];\n  let pr2i = pi / (rhoi * rhoi);\n  var sum_p = vec{D}<f32>(0.0);\n  var sum_v = vec{D}<f32>(0.0);\n{loop_}  var a: vec{D}<f32>;\n  if (SYMMETRIC) {{ a = -sum_p; }} else {{ a = sum_p * (-0.5 / rhoi); }}\n  if (VISC == 1u) {{ a += sum_v * (MU / rhoi); }}\n  if (VISC == 2u) {{ a += sum_v; }}\n  a += GRAVITY;\n  if (WALL != 0u) {{\n    let e = sdf(xi);\n    if (WALL == 1u && e.phi < PEN_R) {{ a += e.grad * (PEN_K * (PEN_R - e.phi)); }}\n    if (WALL == 2u && e.phi < H) {{\n      let pw = max(pi, 0.0);\n      var f: f32;\n      if (SYMMETRIC) {{ f = (pw / (rhoi * rhoi) + pw / (RHO0 * RHO0)) * RHO0; }} else {{ f = pw / rhoi; }}\n      let wt = wall_terms(xi, e);\n      a += wt.share_grad * (-f);\n      let j = wt.hydro_n + wt.hydro_t * min(pw / SURFACE_P, 1.0);\n      if (SYMMETRIC) {{ a += j; }} else {{ a += j * (RHO0 / (2.0 * rhoi)); }}\n{friction_line}    }}\n  }}\n  var o = vec4<f32>(0.0);\n  for (var k = 0u; k < {D}u; k++) {{ o[k] = a[k]; }}\n  acc[i] = o;\n  amag = length(a);\n  if (!finite(amag)) {{ amag = bitcast<f32>(0x7f800000u); }}\n  }}\n  let amax = wg_max(lid, bitcast<u32>(amag));\n  if (lid == 0u) {{ atomicMax(&status[S_MAX_ACC], amax); }}\n}}\n",
                loop_ = neighbour_loop(
                    mode,
                    &format!(
                        "      if (j == i || d2 >= H2) {{ continue; }}\n      let d = sqrt(d2);\n      let gf = kp_gf(d);\n      let rhoj = rho[j];\n      if (SYMMETRIC) {{ sum_p += r * (mass[j] * (pr2i + prs[j] / (rhoj * rhoj)) * gf); }}\n      else {{ sum_p += r * ((pi + prs[j]) * (mass[j] / rhoj) * gf); }}\n{}",
                        match ph_visc(scene) {
                            1 =>
                                "      sum_v += (pos_of(vel[j]) - vi) * (mass[j] / rhoj * kv_lap(d));",
                            2 =>
                                "      let vr = min(dot(vi - pos_of(vel[j]), r), 0.0);\n      let rho_bar = (rhoi + rhoj) * 0.5;\n      let inv = 1.0 / ((d2 + 0.01 * H * H) * rho_bar);\n      let mu = H * vr * rho_bar * inv;\n      let pij = H * vr * inv * (BETA * mu - ALPHA * C0);\n      sum_v -= r * (mass[j] * pij * gf);",
                            _ => "",
                        }
                    )
                ),
                share = sdf_wgsl::emit_wall_terms::<D>(&scene.boundary.geometry) + &friction_wgsl,
                friction_line = if friction_wgsl.is_empty() {
                    ""
                } else {
                    "      a += wall_friction(xi, e, vi);\n"
                },
            )
        }
        Pass::Control => format!(
            "{single}  if (atomicLoad(&status[S_NBR_MAX]) > params.cap) {{ atomicStore(&status[S_HALT], HALT_OVERFLOW); return; }}\n  if (atomicLoad(&status[S_FAIL]) != NO_FAILURE) {{ atomicStore(&status[S_HALT], HALT_FAILED); return; }}\n  var dt = DT_FIXED;\n  if (CFL) {{\n    let vmax = bitcast<f32>(atomicLoad(&status[S_PREV_SPEED]));\n    let amax = bitcast<f32>(atomicLoad(&status[S_MAX_ACC]));\n    dt = DT_MAX;\n    if (C0 + vmax > 0.0) {{ dt = min(dt, LAMBDA_V * H / (C0 + vmax)); }}\n    if (amax > 0.0 && finite(amax)) {{ dt = min(dt, LAMBDA_F * sqrt(H / amax)); }}\n{nu_line}    if (dt < DT_MIN) {{\n      atomicStore(&status[S_FAILED_DT], bitcast<u32>(dt));\n      atomicStore(&status[S_HALT], HALT_DT);\n      return;\n    }}\n  }}\n  let rem = bitcast<f32>(atomicLoad(&status[S_REMAINING]));\n  if (dt >= rem) {{ dt = rem; atomicStore(&status[S_LANDED], 1u); }}\n  atomicStore(&status[S_DT], bitcast<u32>(dt));\n}}\n",
            // A constant expression dividing by NU = 0 would not compile.
            nu_line = if scene.kinematic_viscosity() > 0.0 {
                "    dt = min(dt, LAMBDA_NU * H * H / NU);\n"
            } else {
                ""
            }
        ),
        Pass::Continuity => format!(
            "{DENSITY_MAP}{share}{header}  if (!live) {{ return; }}\n  let dt = bitcast<f32>(atomicLoad(&status[S_DT]));\n  var relax = 1.0;\n  if (DAMPING && bitcast<f32>(atomicLoad(&status[S_DAMP_LEFT])) > 0.0) {{ relax = 1.0 / (1.0 + DAMP_RATE * dt); }}\n  let xi = pos_of(pos[i]);\n  let vi = (pos_of(vel[i]) + pos_of(acc[i]) * dt) * relax;\n  let rhoi = rho[i];\n  let qi = rhoi * drho_dp(rhoi);\n  var flux = 0.0;\n  var diffusion = 0.0;\n{loop_}  var rate = flux + diffusion * DIFFUSION;\n  if (WALL == 2u) {{ let e = sdf(xi); if (e.phi < H) {{ rate += RHO0 * dot(wall_terms(xi, e).share_grad, vi); }} }}\n  let next = rhoi + dt * rate;\n  if (!finite(next) || next <= 0.0) {{ atomicMin(&status[S_FAIL], i * 4u + 3u); }}\n  rho_next[i] = next;\n}}\n",
            // The neighbours' velocities after the kick, as the integration
            // forms them.
            loop_ = neighbour_loop(
                mode,
                "      if (j == i || d2 >= H2) { continue; }\n      let gf = kd_gf(sqrt(d2));\n      let vj = (pos_of(vel[j]) + pos_of(acc[j]) * dt) * relax;\n      flux += mass[j] * dot(vi - vj, r) * gf;\n      let rhoj = rho[j];\n      let raw = rhoj - rhoi;\n      let ex = raw + (qi + rhoj * drho_dp(rhoj)) * 0.5 * dot(GRAVITY, r);\n      let lim = select(0.0, select(raw, ex, abs(ex) < abs(raw)), ex * raw > 0.0);\n      let excess = select(ex, lim, DISSIPATIVE);\n      diffusion -= excess * (mass[j] / rhoj) * d2 * gf / (d2 + ETA2);"
            ),
            share = sdf_wgsl::emit_wall_terms::<D>(&scene.boundary.geometry)
        ),
        Pass::Integrate => format!(
            "{REDUCE}{header}  var speed = 0.0;\n  var guarded = 0u;\n  if (live) {{\n  let dt = bitcast<f32>(atomicLoad(&status[S_DT]));\n  var v = pos_of(vel[i]) + pos_of(acc[i]) * dt;\n  if (DAMPING && bitcast<f32>(atomicLoad(&status[S_DAMP_LEFT])) > 0.0) {{ v = v * (1.0 / (1.0 + DAMP_RATE * dt)); }}\n  var x = pos_of(pos[i]) + v * dt;\n  if (GUARD) {{\n    var e = sdf(x);\n    if (e.phi < MARGIN) {{\n      guarded = 1u;\n      for (var it = 0u; it < 4u; it++) {{\n        x += e.grad * (MARGIN - e.phi);\n        e = sdf(x);\n        if (e.phi >= MARGIN) {{ break; }}\n      }}\n      let vn = dot(v, e.grad);\n      if (vn < 0.0) {{ v -= e.grad * vn; }}\n    }}\n  }}\n  var ok_x = true;\n  for (var k = 0u; k < {D}u; k++) {{ ok_x = ok_x && finite(x[k]); }}\n  speed = length(v);\n  if (!ok_x) {{ atomicMin(&status[S_FAIL], i * 4u + 1u); }}\n  else if (!finite(speed) || speed > SPEED_LIMIT) {{ atomicMin(&status[S_FAIL], i * 4u + 2u); }}\n  if (!finite(speed)) {{ speed = bitcast<f32>(0x7f800000u); }}\n  var px = vec4<f32>(0.0);\n  var pv = vec4<f32>(0.0);\n  for (var k = 0u; k < {D}u; k++) {{ px[k] = x[k]; pv[k] = v[k]; }}\n  if (CONTINUITY) {{\n    let rn = rho_next[i];\n    pv.w = rn;\n    rho[i] = rn;\n    prs[i] = pressure(rn);\n  }}\n  pos_out[i] = px;\n  vel_out[i] = pv;\n  }}\n  let smax = wg_max(lid, bitcast<u32>(speed));\n  let gsum = wg_sum(lid, guarded);\n  if (lid == 0u) {{\n    atomicMax(&status[S_MAX_SPEED], smax);\n    if (gsum > 0u) {{ atomicAdd(&status[S_GUARD], gsum); }}\n  }}\n}}\n"
        ),
        Pass::End => format!(
            "{single}  if (atomicLoad(&status[S_FAIL]) != NO_FAILURE) {{ atomicStore(&status[S_HALT], HALT_FAILED); return; }}\n  let dt = atomicLoad(&status[S_DT]);\n  let k = atomicLoad(&status[S_STEPS]);\n  atomicStore(&status[S_WORDS + k], dt);\n  atomicStore(&status[S_STEPS], k + 1u);\n  let rem = bitcast<f32>(atomicLoad(&status[S_REMAINING])) - bitcast<f32>(dt);\n  atomicStore(&status[S_REMAINING], bitcast<u32>(rem));\n  atomicStore(&status[S_DAMP_LEFT], bitcast<u32>(bitcast<f32>(atomicLoad(&status[S_DAMP_LEFT])) - bitcast<f32>(dt)));\n  if (atomicLoad(&status[S_LANDED]) != 0u) {{ atomicStore(&status[S_HALT], HALT_LANDED); }}\n}}\n"
        ),
    };
    format!("{head}{body}")
}

fn ph_visc(scene: &Scene) -> u32 {
    match scene.physics.viscosity {
        ViscositySpec::None | ViscositySpec::Mueller { mu: 0.0 } => 0,
        ViscositySpec::Mueller { .. } => 1,
        ViscositySpec::Monaghan { .. } => 2,
    }
}
