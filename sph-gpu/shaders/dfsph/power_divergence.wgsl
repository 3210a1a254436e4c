// One power iteration of DFSPH's relaxation estimate: y = -diag^-1 D ap
// (that is diag(A)^-1 A applied to the vector, at dt = 1) into the
// residual buffer, and per workgroup the sums of m diag y^2 and of the
// vector's m diag v^2 into the partial sums: the norm of M diag(A), in
// which diag(A)^-1 A is symmetric and one iteration's ratio never exceeds
// its largest eigenvalue (`sph_cpu::scheme::dfsph`'s `norm_weight`).
#define RATE_PRESSURE
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::reduce::wg_sum2
#import sph::density_rate::rate
#import sph::particles::mass

@group(0) @binding(23) var<storage, read> diag: array<f32>;
@group(0) @binding(25) var<storage, read> kappa: array<f32>;
@group(0) @binding(26) var<storage, read_write> y_out: array<f32>;
@group(0) @binding(29) var<storage, read_write> partials: array<vec2<f32>>;

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted();
  var mine = vec2<f32>(0.0);
  if (live) {
    let r = rate(i);
    let d = diag[i];
    var y = 0.0;
    if (d > 0.0) {
      y = -r / d;
    }
    y_out[i] = y;
    let w = max(mass[i] * d, 0.0);
    mine = vec2<f32>(w * y * y, w * kappa[i] * kappa[i]);
  }
  let sum = wg_sum2(lid, mine);
  if (lid == 0u && i < params.n) {
    partials[i / #{WG}u] = sum;
  }
}
