// Evaluates the generated boundary SDF at points (conformance tests of the
// generated geometry against the CPU's SdfTree): (grad, phi) per point.
// Its buffers are its own, at bindings no solver buffer has.
#import sph::geometry::sdf
#import sph::particles::{vecd, vec4_of}

@group(0) @binding(30) var<storage, read> points: array<vec4<f32>>;
@group(0) @binding(31) var<storage, read_write> results: array<vec4<f32>>;

@compute @workgroup_size(#{WG})
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
  let i = id.x;
  if (i >= arrayLength(&points)) {
    return;
  }
  let e = sdf(vecd(points[i]));
  var o = vec4_of(e.grad);
  o.w = e.phi;
  results[i] = o;
}
