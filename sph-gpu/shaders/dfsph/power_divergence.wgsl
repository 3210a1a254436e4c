// One power iteration of DFSPH's relaxation estimate: y = -diag^-1 D ap
// (that is diag(A)^-1 A applied to the vector, at dt = 1) into the
// residual buffer, and per workgroup the sums of y^2 and of the vector's
// squares into the partial sums.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::particles::{mass, position, vecd}
#import sph::pairs::pair
#import sph::dfsph::grad_w
#ifdef NEIGHBOUR_LISTS
#import sph::lists as nbrs
#else
#import sph::cells as nbrs
#endif

@group(0) @binding(23) var<storage, read> diag: array<f32>;
@group(0) @binding(25) var<storage, read> kappa: array<f32>;
@group(0) @binding(26) var<storage, read_write> y_out: array<f32>;
@group(0) @binding(27) var<storage, read> ap: array<vec4<f32>>;
@group(0) @binding(28) var<storage, read> wall_grad: array<vec4<f32>>;
@group(0) @binding(29) var<storage, read_write> partials: array<vec2<f32>>;

var<workgroup> red: array<vec2<f32>, #{WG}>;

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
    let xi = position(i);
    let ui = vecd(ap[i]);
    var sum = 0.0;
    var ranges = nbrs::ranges(i, xi);
    while (nbrs::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, nbrs::at(i, t));
        if (p.j == i || p.dist_sq >= params.h_sq) {
          continue;
        }
        sum += mass[p.j] * dot(ui - vecd(ap[p.j]), grad_w(p.r, p.dist_sq));
      }
    }
    let r = sum + dot(vecd(wall_grad[i]), ui);
    let d = diag[i];
    var y = 0.0;
    if (d > 0.0) {
      y = -r / d;
    }
    y_out[i] = y;
    mine = vec2<f32>(y * y, kappa[i] * kappa[i]);
  }
  red[lid] = mine;
  workgroupBarrier();
  for (var s = #{WG}u / 2u; s > 0u; s = s >> 1u) {
    if (lid < s) {
      red[lid] = red[lid] + red[lid + s];
    }
    workgroupBarrier();
  }
  if (lid == 0u && i < params.n) {
    partials[i / #{WG}u] = red[0];
  }
}
