// Closes the divergence solve (`dfsph::divergence_finish`, `predict`): its
// stiffnesses carried as kappa dt (field 1), the divergence-free
// velocities v + dt ap, then the non-pressure forces' prediction v* = (v
// + dt a), relaxed while the damping lasts, into the other side.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::{velocity, acceleration, vecd, vec4_of}

@group(0) @binding(6) var<storage, read_write> vel_out: array<vec4<f32>>;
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
  carried[params.n + i] = kappa[i] * dt;
  var relax = 1.0;
#ifdef DAMPING
  if (st::f32_word(st::S_DAMP_LEFT) > 0.0) {
    relax = 1.0 / (1.0 + params.damp_rate * dt);
  }
#endif
  let vn = velocity(i) + vecd(ap[i]) * dt;
  vel_out[i] = vec4_of((vn + acceleration(i) * dt) * relax);
}
