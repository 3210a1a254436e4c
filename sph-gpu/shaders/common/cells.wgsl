// Neighbours found on the fly: the particles of the 3^DIM cells around a
// particle, as ranges of the bucket-sorted particles, each hash bucket
// visited once. Every neighbour loop has one shape in both modes
// (`sph::lists` gives the same functions):
//
//   var ranges = nbrs::ranges(i, xi);
//   while (nbrs::next_range(&ranges)) {
//     for (var t = ranges.start; t < ranges.end; t++) {
//       let p = pair(xi, nbrs::at(i, t));
//       if (p.dist_sq >= params.h_sq) { continue; }
//       ...
//
// so the inner loop, where the time goes, carries no cursor state.
#define_import_path sph::cells

#import sph::params::params
#import sph::grid::{STENCIL, bucket_of, cell_of, stencil_offset, wrap_cell}

@group(0) @binding(16) var<storage, read> offsets: array<u32>;
@group(0) @binding(18) var<storage, read> sorted: array<u32>;

struct Ranges {
  // The range the last `next_range` found.
  start: u32,
  end: u32,
  ci: vec#{DIM}<i32>,
  cell: u32,
  nseen: u32,
  seen: array<u32, 27>,
}

fn ranges(i: u32, xi: vec#{DIM}<f32>) -> Ranges {
  var r: Ranges;
  r.ci = cell_of(xi);
  return r;
}

// Advances to the next stencil cell's bucket not visited yet; false when
// the stencil is done.
fn next_range(r: ptr<function, Ranges>) -> bool {
  while ((*r).cell < STENCIL) {
    let b = bucket_of(wrap_cell((*r).ci + stencil_offset((*r).cell)));
    (*r).cell += 1u;
    var dup = false;
    for (var s = 0u; s < (*r).nseen; s++) {
      if ((*r).seen[s] == b) {
        dup = true;
      }
    }
    if (dup) {
      continue;
    }
    (*r).seen[(*r).nseen] = b;
    (*r).nseen += 1u;
    (*r).start = offsets[b];
    (*r).end = offsets[b + 1u];
    return true;
  }
  return false;
}

// The particle at slot t of a range.
fn at(i: u32, t: u32) -> u32 {
  return sorted[t];
}
