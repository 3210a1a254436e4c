// Neighbours from the lists the neighbour pass stored (entry k of particle
// i at k n + i, at most `cap` of them): the same cursor as `sph::cells`.
#define_import_path sph::lists

#import sph::params::params
#import sph::particles::position
#import sph::domain::displacement

@group(0) @binding(19) var<storage, read> nbr_count: array<u32>;
@group(0) @binding(20) var<storage, read> nbr_list: array<u32>;

struct Cursor {
  // The neighbour found by the last `next`, x_i - x_j and |x_i - x_j|^2.
  j: u32,
  r: vec#{DIM}<f32>,
  dist_sq: f32,
  xi: vec#{DIM}<f32>,
  i: u32,
  k: u32,
  len: u32,
}

fn start(i: u32, xi: vec#{DIM}<f32>) -> Cursor {
  var c: Cursor;
  c.xi = xi;
  c.i = i;
  c.k = 0u;
  c.len = min(nbr_count[i], params.cap);
  return c;
}

// Advances to the next neighbour; false when there is none left.
fn next(c: ptr<function, Cursor>) -> bool {
  if ((*c).k >= (*c).len) {
    return false;
  }
  let j = nbr_list[(*c).k * params.n + (*c).i];
  (*c).k += 1u;
  let r = displacement((*c).xi, position(j));
  (*c).j = j;
  (*c).r = r;
  (*c).dist_sq = dot(r, r);
  return true;
}
