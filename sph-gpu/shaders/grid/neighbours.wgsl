// Neighbour lists (lists mode): every j within h of i (i itself included)
// from the 3^DIM cells around it; the first `cap` stored, all counted, so
// that an overflow is seen (the control pass then halts the batch and the
// host regrows the lists).
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::neighbour_stats
#import sph::particles::position
#import sph::pairs::pair
#import sph::cells

@group(0) @binding(19) var<storage, read_write> nbr_count: array<u32>;
@group(0) @binding(20) var<storage, read_write> nbr_list: array<u32>;

@compute @workgroup_size(#{WG})
fn main(
  @builtin(global_invocation_id) gid: vec3<u32>,
  @builtin(num_workgroups) nw: vec3<u32>,
  @builtin(local_invocation_index) lid: u32,
) {
  let i = thread_index(gid, nw);
  let live = i < params.n && !st::halted();
  var count = 0u;
  if (live) {
    let xi = position(i);
    var ranges = cells::ranges(i, xi);
    while (cells::next_range(&ranges)) {
      for (var t = ranges.start; t < ranges.end; t++) {
        let p = pair(xi, cells::at(i, t));
        if (p.dist_sq >= params.h_sq) {
          continue;
        }
        if (count < params.cap) {
          nbr_list[count * params.n + i] = p.j;
        }
        count++;
      }
    }
    nbr_count[i] = count;
  }
  neighbour_stats::record(lid, count, live);
}
