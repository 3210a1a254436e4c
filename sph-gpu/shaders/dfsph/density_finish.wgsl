// Closes the density solve (`dfsph::density_finish`): its stiffnesses
// carried (field 0), the corrected velocities v* + dt ap, and the
// pressures the step reports, p = (kappa + kappa_div) rho^2 (both solves
// push within the step; the divergence solve's carried as kappa dt).
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::{rho, vecd, vec4_of}

@group(0) @binding(6) var<storage, read_write> vel_out: array<vec4<f32>>;
@group(0) @binding(13) var<storage, read_write> prs_out: array<f32>;
@group(0) @binding(21) var<storage, read_write> carried: array<f32>;
@group(0) @binding(25) var<storage, read> kappa: array<f32>;
@group(0) @binding(27) var<storage, read> ap: array<vec4<f32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let dt = st::f32_word(st::S_DT);
  let k = kappa[i];
  carried[i] = k;
  vel_out[i] = vec4_of(vecd(vel_out[i]) + vecd(ap[i]) * dt);
  let r = rho[i];
  prs_out[i] = (k + carried[params.n + i] / dt) * r * r;
}
