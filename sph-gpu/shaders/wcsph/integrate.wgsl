// Symplectic Euler into the other side of the position/velocity ping-pong
// (v + a dt, relaxed while the damping lasts; x + v dt; DFSPH: the drift
// with the solves' velocities already there), the guard
// (GUARD), the stability check, the count of particles inside the solid;
// with CONTINUITY the new density rides in the velocities' w (and, but
// for DFSPH, its pressure by the state equation). Reduces the
// largest speed and the guard's activations. With SHIFTING the step's
// shift is added to `v dt`, its corrections to the velocity and density.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::reduce::{wg_max, wg_sum}
#import sph::particles::{position, velocity, acceleration, vecd, vec4_of}
#import sph::eos::pressure
#import sph::geometry::sdf
#import sph::domain::wrap

@group(0) @binding(4) var<storage, read_write> pos_out: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> vel_out: array<vec4<f32>>;
#ifdef SHIFTING
// The step's shifts and their corrections (`wcsph/shift.wgsl`).
@group(0) @binding(31) var<storage, read> shift: array<vec4<f32>>;
#endif
#ifdef CONTINUITY
@group(0) @binding(11) var<storage, read_write> rho: array<f32>;
@group(0) @binding(12) var<storage, read> rho_next: array<f32>;
@group(0) @binding(13) var<storage, read_write> prs: array<f32>;
#endif

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted();
  var speed = 0.0;
  var guarded = 0u;
  var outside = 0u;
  if (live) {
    let dt = st::f32_word(st::S_DT);
#ifdef DFSPH
    // DFSPH's corrected velocities are already on the other side.
    var v = vecd(vel_out[i]);
#else
    var v = velocity(i) + acceleration(i) * dt;
#ifdef DAMPING
    if (st::f32_word(st::S_DAMP_LEFT) > 0.0) {
      v = v * (1.0 / (1.0 + params.damp_rate * dt));
    }
#endif
#endif
#ifdef SHIFTING
    let sh = shift[2u * i];
    v += vecd(shift[2u * i + 1u]);
    var x = wrap(position(i) + v * dt + vecd(sh));
#else
    var x = wrap(position(i) + v * dt);
#endif
    var e = sdf(x);
#ifdef GUARD
    if (e.phi < params.margin) {
      guarded = 1u;
      for (var it = 0u; it < 4u; it++) {
        x += e.grad * (params.margin - e.phi);
        e = sdf(x);
        if (e.phi >= params.margin) {
          break;
        }
      }
      let vn = dot(v, e.grad);
      if (vn < 0.0) {
        v -= e.grad * vn;
      }
    }
#endif
    outside = select(0u, 1u, e.phi < 0.0);
    var ok_x = true;
    for (var k = 0u; k < #{DIM}u; k++) {
      ok_x = ok_x && st::finite(x[k]);
    }
    speed = length(v);
    if (!ok_x) {
      st::fail(i, st::FAIL_POSITION);
    } else if (!st::finite(speed) || speed > params.speed_limit) {
      st::fail(i, st::FAIL_VELOCITY);
    }
    if (!st::finite(speed)) {
      speed = st::infinity();
    }
    var pv = vec4_of(v);
#ifdef CONTINUITY
#ifdef SHIFTING
    let rn = rho_next[i] + sh.w;
#else
    let rn = rho_next[i];
#endif
    pv.w = rn;
    rho[i] = rn;
#ifndef DFSPH
    // DFSPH keeps the pressures its solves applied (density finish).
    prs[i] = pressure(rn);
#endif
#endif
    pos_out[i] = vec4_of(x);
    vel_out[i] = pv;
  }
  let smax = wg_max(lid, bitcast<u32>(speed));
  let gsum = wg_sum(lid, guarded);
  let osum = wg_sum(lid, outside);
  if (lid == 0u) {
    st::max_word(st::S_MAX_SPEED, smax);
    if (gsum > 0u) {
      st::add_word(st::S_GUARD, gsum);
    }
    if (osum > 0u) {
      st::add_word(st::S_OUTSIDE, osum);
    }
  }
}
