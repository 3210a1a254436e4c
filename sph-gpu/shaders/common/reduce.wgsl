// Workgroup reductions: a pass reduces per workgroup in shared memory and
// touches each status word once per workgroup. Every thread of the
// workgroup must call them (barriers need uniform control flow).
#define_import_path sph::reduce

const WG: u32 = #{WG}u;

var<workgroup> red: array<u32, WG>;

fn wg_max(lid: u32, v: u32) -> u32 {
  red[lid] = v;
  workgroupBarrier();
  for (var s = WG / 2u; s > 0u; s = s >> 1u) {
    if (lid < s) {
      red[lid] = max(red[lid], red[lid + s]);
    }
    workgroupBarrier();
  }
  let r = red[0];
  workgroupBarrier();
  return r;
}

fn wg_min(lid: u32, v: u32) -> u32 {
  red[lid] = v;
  workgroupBarrier();
  for (var s = WG / 2u; s > 0u; s = s >> 1u) {
    if (lid < s) {
      red[lid] = min(red[lid], red[lid + s]);
    }
    workgroupBarrier();
  }
  let r = red[0];
  workgroupBarrier();
  return r;
}

fn wg_sum(lid: u32, v: u32) -> u32 {
  red[lid] = v;
  workgroupBarrier();
  for (var s = WG / 2u; s > 0u; s = s >> 1u) {
    if (lid < s) {
      red[lid] = red[lid] + red[lid + s];
    }
    workgroupBarrier();
  }
  let r = red[0];
  workgroupBarrier();
  return r;
}

var<workgroup> red2: array<vec2<f32>, WG>;

// The workgroup's sum of a pair of f32 (a tree in shared memory: the same
// order on every run).
fn wg_sum2(lid: u32, v: vec2<f32>) -> vec2<f32> {
  red2[lid] = v;
  workgroupBarrier();
  for (var s = WG / 2u; s > 0u; s = s >> 1u) {
    if (lid < s) {
      red2[lid] = red2[lid] + red2[lid + s];
    }
    workgroupBarrier();
  }
  let r = red2[0];
  workgroupBarrier();
  return r;
}
