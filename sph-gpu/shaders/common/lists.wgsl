// Neighbours from the lists the neighbour pass stored (entry k of particle
// i at k n + i, at most `cap` of them): one range, with the functions of
// `sph::cells` (see there for the loop every pass writes).
#define_import_path sph::lists

#import sph::params::params

@group(0) @binding(19) var<storage, read> nbr_count: array<u32>;
@group(0) @binding(20) var<storage, read> nbr_list: array<u32>;

struct Ranges {
  // The range the last `next_range` found.
  start: u32,
  end: u32,
  len: u32,
  given: bool,
}

fn ranges(i: u32, xi: vec#{DIM}<f32>) -> Ranges {
  var r: Ranges;
  r.len = min(nbr_count[i], params.cap);
  return r;
}

// The particle's list, once.
fn next_range(r: ptr<function, Ranges>) -> bool {
  if ((*r).given) {
    return false;
  }
  (*r).given = true;
  (*r).start = 0u;
  (*r).end = (*r).len;
  return true;
}

// The neighbour at entry t of particle i's list.
fn at(i: u32, t: u32) -> u32 {
  return nbr_list[t * params.n + i];
}
