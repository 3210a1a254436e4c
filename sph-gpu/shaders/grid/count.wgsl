// Neighbour statistics without lists, for schemes whose passes do not
// count as they go: every j within h of i from the 3^DIM cells.
#import sph::params::{params, thread_index}
#import sph::status as st
#import sph::neighbour_stats
#import sph::particles::position
#import sph::pairs::pair
#import sph::cells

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
        count += select(0u, 1u, p.dist_sq < params.h_sq);
      }
    }
  }
  neighbour_stats::record(lid, count, live);
}
