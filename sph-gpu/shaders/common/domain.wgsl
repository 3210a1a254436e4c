// The simulation box (`sph_core::Domain`): the one place a pair's
// displacement is formed on the device, the minimum image on periodic axes
// (PERIODIC), and the wrap of positions back into the box.
#define_import_path sph::domain

#import sph::params::params

// x_i - x_j, through the wrap on periodic axes.
fn displacement(xi: vec#{DIM}<f32>, xj: vec#{DIM}<f32>) -> vec#{DIM}<f32> {
  var r = xi - xj;
#ifdef PERIODIC
  for (var k = 0u; k < #{DIM}u; k++) {
    let l = params.dom_period[k];
    if (l > 0.0) {
      r[k] = r[k] - l * round(r[k] / l);
    }
  }
#endif
  return r;
}

// x brought into [lower, upper) on periodic axes (`Domain::wrap`).
fn wrap(x: vec#{DIM}<f32>) -> vec#{DIM}<f32> {
  var w = x;
#ifdef PERIODIC
  for (var k = 0u; k < #{DIM}u; k++) {
    let l = params.dom_period[k];
    let lo = params.dom_lower[k];
    if (l > 0.0 && (w[k] < lo || w[k] >= lo + l)) {
      w[k] = w[k] - l * floor((w[k] - lo) / l);
      if (w[k] >= lo + l) {
        w[k] = lo;
      }
    }
  }
#endif
  return w;
}
