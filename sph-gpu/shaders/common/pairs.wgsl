// A pair (i, j) as every neighbour loop sees it: j, the displacement
// x_i - x_j (through `sph::domain`) and its squared length.
#define_import_path sph::pairs

#import sph::particles::position
#import sph::domain::displacement

struct Pair {
  j: u32,
  r: vec#{DIM}<f32>,
  dist_sq: f32,
}

fn pair(xi: vec#{DIM}<f32>, j: u32) -> Pair {
  let r = displacement(xi, position(j));
  return Pair(j, r, dot(r, r));
}
