// The hashed grid of cells of side h (the CPU's spatial hash).
#define_import_path sph::grid

#import sph::params::params

#if DIM == 2
const STENCIL: u32 = 9u;
#else
const STENCIL: u32 = 27u;
#endif

// floor(x / h); on a periodic axis (PERIODIC), its floor(L / h) cells
// of side L / n from the lower face (`sph_cpu::neighbour_search::Cells`).
fn cell_of(x: vec#{DIM}<f32>) -> vec#{DIM}<i32> {
  var c = vec#{DIM}<i32>(floor(x * params.inv_h));
#ifdef PERIODIC
  for (var k = 0u; k < #{DIM}u; k++) {
    let n = params.dom_cells[k];
    if (n > 0) {
      let v = i32(floor((x[k] - params.dom_lower[k]) * params.dom_per_length[k]));
      c[k] = clamp(v, 0, n - 1);
    }
  }
#endif
  return c;
}

// A stencil cell past either end of a periodic axis, wrapped to the other.
fn wrap_cell(c: vec#{DIM}<i32>) -> vec#{DIM}<i32> {
  var w = c;
#ifdef PERIODIC
  for (var k = 0u; k < #{DIM}u; k++) {
    let n = params.dom_cells[k];
    if (n > 0) {
      w[k] = ((c[k] % n) + n) % n;
    }
  }
#endif
  return w;
}

fn bucket_of(c: vec#{DIM}<i32>) -> u32 {
  var h = 0x9e3779b9u;
  for (var k = 0u; k < #{DIM}u; k++) {
    h = (h ^ bitcast<u32>(c[k])) * 0x85ebca6bu;
    h = h ^ (h >> 13u);
  }
  h = h * 0xc2b2ae35u;
  h = h ^ (h >> 16u);
  return h & params.mask;
}

// Cell k of the 3^DIM stencil around a cell, as an offset.
fn stencil_offset(k: u32) -> vec#{DIM}<i32> {
  var o = vec#{DIM}<i32>(0);
  var m = k;
  for (var d = 0u; d < #{DIM}u; d++) {
    o[d] = i32(m % 3u) - 1;
    m = m / 3u;
  }
  return o;
}
