// The current particle state, read-only, for the passes that only read it.
// Passes that write a buffer declare it themselves at the same binding.
#define_import_path sph::particles

@group(0) @binding(3) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> mass: array<f32>;
@group(0) @binding(11) var<storage, read> rho: array<f32>;
@group(0) @binding(13) var<storage, read> prs: array<f32>;
@group(0) @binding(14) var<storage, read> acc: array<vec4<f32>>;

// The first DIM components of a stored vec4.
fn vecd(v: vec4<f32>) -> vec#{DIM}<f32> {
#if DIM == 2
  return v.xy;
#else
  return v.xyz;
#endif
}

// A vector stored as vec4 (w zero).
fn vec4_of(v: vec#{DIM}<f32>) -> vec4<f32> {
  var o = vec4<f32>(0.0);
  for (var k = 0u; k < #{DIM}u; k++) {
    o[k] = v[k];
  }
  return o;
}

fn position(i: u32) -> vec#{DIM}<f32> {
  return vecd(pos[i]);
}

fn velocity(i: u32) -> vec#{DIM}<f32> {
  return vecd(vel[i]);
}

fn acceleration(i: u32) -> vec#{DIM}<f32> {
  return vecd(acc[i]);
}
