// The CPU's order of a sum over a particle's neighbours (`sph_core::lanes`):
// neighbour k of its list (k counts the neighbours within h, in list
// order) adds to partial sum k % BLOCK, and the partials join in order,
// ((p_0 + p_1) + p_2) + ..., so that the GPU's density sums add as the
// CPU's lanes do, whatever the CPU's vector width.
#define_import_path sph::lanes

// Partial sums of a lane sum (`sph_core::lanes::BLOCK`).
const BLOCK: u32 = 8u;

// A lane sum under way: its partials and the neighbours added.
struct LaneSum {
  part: array<f32, 8>,
  k: u32,
}

fn lane_sum() -> LaneSum {
  return LaneSum(array<f32, 8>(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 0u);
}

// Adds the next neighbour's term v.
fn add(s: ptr<function, LaneSum>, v: f32) {
  let b = (*s).k % BLOCK;
  (*s).part[b] = (*s).part[b] + v;
  (*s).k = (*s).k + 1u;
}

// Adds a term to partial b (the caller counts the neighbours, as for
// `add_vec`).
fn add_at(s: ptr<function, LaneSum>, b: u32, v: f32) {
  (*s).part[b] = (*s).part[b] + v;
}

// The partials joined in block order.
fn join(s: LaneSum) -> f32 {
  var sum = s.part[0];
  for (var b = 1u; b < BLOCK; b++) {
    sum = sum + s.part[b];
  }
  return sum;
}

// A vector lane sum under way (the force pass's pressure and viscosity
// sums): its partials, each added and joined component by component as
// the CPU's lanes add them.
struct LaneSumVec {
  part: array<vec#{DIM}<f32>, 8>,
}

fn lane_sum_vec() -> LaneSumVec {
  var s: LaneSumVec;
  for (var b = 0u; b < BLOCK; b++) {
    s.part[b] = vec#{DIM}<f32>(0.0);
  }
  return s;
}

// Adds a term to partial b (the caller counts the neighbours: b = k %
// BLOCK, as `add` does for a scalar sum).
fn add_vec(s: ptr<function, LaneSumVec>, b: u32, v: vec#{DIM}<f32>) {
  (*s).part[b] = (*s).part[b] + v;
}

// The partials joined in block order.
fn join_vec(s: LaneSumVec) -> vec#{DIM}<f32> {
  var sum = s.part[0];
  for (var b = 1u; b < BLOCK; b++) {
    sum = sum + s.part[b];
  }
  return sum;
}
