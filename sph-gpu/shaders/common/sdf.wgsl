// The primitives of the boundary's signed distance field (positive in the
// fluid, gradient into the fluid), as `sph_core::geometry` computes them.
// The scene's tree of them is the one generated module, `sph::geometry`.
#define_import_path sph::sdf

struct SdfEval {
  phi: f32,
  grad: vec#{DIM}<f32>,
}

fn axis(k: u32) -> vec#{DIM}<f32> {
  var e = vec#{DIM}<f32>(0.0);
  e[k] = 1.0;
  return e;
}

fn unit_or(v: vec#{DIM}<f32>, fallback: vec#{DIM}<f32>) -> vec#{DIM}<f32> {
  let n = length(v);
  if (n > 0.0) {
    return v / n;
  }
  return fallback;
}

fn sign_of(x: f32) -> f32 {
  return select(-1.0, 1.0, x >= 0.0);
}

// A solid box centred at c with half extents hext (fluid outside).
fn solid_box(p: vec#{DIM}<f32>, c: vec#{DIM}<f32>, hext: vec#{DIM}<f32>) -> SdfEval {
  let rel = p - c;
  let q = abs(rel) - hext;
  let o = max(q, vec#{DIM}<f32>(0.0));
  let d = length(o);
  var s = vec#{DIM}<f32>(0.0);
  for (var k = 0u; k < #{DIM}u; k++) {
    s[k] = sign_of(rel[k]);
  }
  if (d > 0.0) {
    return SdfEval(d, o / d * s);
  }
  var best = 0u;
  for (var k = 1u; k < #{DIM}u; k++) {
    if (q[k] > q[best]) {
      best = k;
    }
  }
  return SdfEval(q[best], axis(best) * s[best]);
}

// The fluid domain's complement: the solid's evaluation turned inside out.
fn inverted(e: SdfEval) -> SdfEval {
  return SdfEval(-e.phi, -e.grad);
}
