// Exclusive prefix sum of a u32 buffer, one level: each workgroup scans a
// block of WG in shared memory and writes the block's sum; `add_blocks`
// adds the scanned block sums back (`sph_gpu::scan` drives the levels).
struct ScanParams {
  len: u32,
  groups_x: u32,
  pad0: u32,
  pad1: u32,
}

@group(0) @binding(0) var<uniform> sp: ScanParams;
@group(0) @binding(1) var<storage, read_write> data: array<u32>;
@group(0) @binding(2) var<storage, read_write> sums: array<u32>;

const WG: u32 = #{WG}u;

var<workgroup> tile: array<u32, WG>;

@compute @workgroup_size(#{WG})
fn scan_blocks(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
  let block = wid.x + wid.y * sp.groups_x;
  let i = block * WG + lid.x;
  var v = 0u;
  if (i < sp.len) {
    v = data[i];
  }
  tile[lid.x] = v;
  workgroupBarrier();
  for (var off = 1u; off < WG; off = off * 2u) {
    var t = 0u;
    if (lid.x >= off) {
      t = tile[lid.x - off];
    }
    workgroupBarrier();
    tile[lid.x] = tile[lid.x] + t;
    workgroupBarrier();
  }
  if (i < sp.len) {
    data[i] = tile[lid.x] - v;
  }
  if (lid.x == WG - 1u) {
    sums[block] = tile[lid.x];
  }
}

@compute @workgroup_size(#{WG})
fn add_blocks(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
  let block = wid.x + wid.y * sp.groups_x;
  let i = block * WG + lid.x;
  if (i < sp.len) {
    data[i] = data[i] + sums[block];
  }
}
