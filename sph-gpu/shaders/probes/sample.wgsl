// The scene's probes (`sph_core::probes`): at each probe point, the sums
// over the particles within the support of the density kernel,
// `(sum V_j W_j, sum V_j W_j (p_j + rho_j g . (x - x_j)))` with
// `V_j = m_j / rho_j`. The host records the grid's hash, scan and scatter
// of the current positions first, so that the 3^DIM cells around a point
// hold every particle within h of it. Its two buffers are its own, at
// bindings no solver buffer has.
#import sph::params::{params, gravity}
#import sph::particles::{mass, rho, prs, position, vecd}
#import sph::roles::density_w
#import sph::domain::displacement
#import sph::cells as nbrs

@group(0) @binding(32) var<storage, read> points: array<vec4<f32>>;
@group(0) @binding(33) var<storage, read_write> sums: array<vec2<f32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
  let k = id.x;
  if (k >= arrayLength(&points)) {
    return;
  }
  let x = vecd(points[k]);
  let g = gravity();
  var volume = 0.0;
  var pressure = 0.0;
  var ranges = nbrs::ranges(k, x);
  while (nbrs::next_range(&ranges)) {
    for (var t = ranges.start; t < ranges.end; t++) {
      let j = nbrs::at(k, t);
      let r = displacement(x, position(j));
      let d2 = dot(r, r);
      if (d2 >= params.h_sq) {
        continue;
      }
      let vw = mass[j] / rho[j] * density_w(sqrt(d2));
      volume += vw;
      // The hydrostatic head from x_j up to the point.
      pressure += vw * (prs[j] + rho[j] * dot(g, r));
    }
  }
  sums[k] = vec2<f32>(volume, pressure);
}
