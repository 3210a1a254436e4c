// Neighbours found on the fly: a cursor over the particles of the 3^DIM
// cells around a particle, each hash bucket visited once, yielding every j
// closer than h (i itself included) with its displacement and squared
// distance. The neighbour-list pass builds its lists with it; passes use it
// directly when lists are off.
#define_import_path sph::cells

#import sph::params::params
#import sph::particles::position
#import sph::domain::displacement
#import sph::grid::{STENCIL, bucket_of, cell_of, stencil_offset}

@group(0) @binding(16) var<storage, read> offsets: array<u32>;
@group(0) @binding(18) var<storage, read> sorted: array<u32>;

struct Cursor {
  // The neighbour found by the last `next`, x_i - x_j and |x_i - x_j|^2.
  j: u32,
  r: vec#{DIM}<f32>,
  dist_sq: f32,
  xi: vec#{DIM}<f32>,
  ci: vec#{DIM}<i32>,
  cell: u32,
  t: u32,
  end: u32,
  nseen: u32,
  seen: array<u32, 27>,
}

fn start(i: u32, xi: vec#{DIM}<f32>) -> Cursor {
  var c: Cursor;
  c.xi = xi;
  c.ci = cell_of(xi);
  c.cell = 0u;
  c.t = 0u;
  c.end = 0u;
  c.nseen = 0u;
  return c;
}

// Advances to the next neighbour; false when there is none left.
fn next(c: ptr<function, Cursor>) -> bool {
  loop {
    if ((*c).t < (*c).end) {
      let j = sorted[(*c).t];
      (*c).t += 1u;
      let r = displacement((*c).xi, position(j));
      let d2 = dot(r, r);
      if (d2 >= params.h_sq) {
        continue;
      }
      (*c).j = j;
      (*c).r = r;
      (*c).dist_sq = d2;
      return true;
    }
    if ((*c).cell >= STENCIL) {
      return false;
    }
    let b = bucket_of((*c).ci + stencil_offset((*c).cell));
    (*c).cell += 1u;
    var dup = false;
    for (var s = 0u; s < (*c).nseen; s++) {
      if ((*c).seen[s] == b) {
        dup = true;
      }
    }
    if (dup) {
      continue;
    }
    (*c).seen[(*c).nseen] = b;
    (*c).nseen += 1u;
    (*c).t = offsets[b];
    (*c).end = offsets[b + 1u];
  }
  return false;
}
