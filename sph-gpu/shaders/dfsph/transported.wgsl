// DFSPH's transported density (CONTINUITY, `dfsph::transported_density`):
// rho^{n+1} = rho^n + dt (D v^{n+1}), the pressure system's own density
// rate under the corrected velocities the density solve left on the other
// side (walls included), into the end-of-step densities that the
// integration carries in the velocities' w.
#define RATE_PREDICTED
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::rho
#import sph::density_rate::rate

@group(0) @binding(12) var<storage, read_write> rho_next: array<f32>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nw: vec3<u32>) {
  let i = thread_index(gid, nw);
  if (i >= params.n || st::halted()) {
    return;
  }
  let dt = st::f32_word(st::S_DT);
  let next = rho[i] + dt * rate(i);
  if (!st::finite(next) || next <= 0.0) {
    st::fail(i, st::FAIL_DENSITY);
  }
  rho_next[i] = next;
}
