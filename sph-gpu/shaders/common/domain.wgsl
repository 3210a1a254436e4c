// The simulation box (`sph_core::Domain`): the one place a pair's
// displacement is formed on the device. Scenes cannot ask for periodic
// axes yet; when they can, the wrap goes here (with the neighbour search
// and the integrator).
#define_import_path sph::domain

// x_i - x_j.
fn displacement(xi: vec#{DIM}<f32>, xj: vec#{DIM}<f32>) -> vec#{DIM}<f32> {
  return xi - xj;
}
