// The neighbour statistics (most, fewest, total) of a workgroup's
// particles into the status words: one atomic per word and workgroup.
// Every thread of the workgroup calls it (`live` false for threads without
// a particle, whose count is 0).
#define_import_path sph::neighbour_stats

#import sph::status as st
#import sph::reduce::{wg_max, wg_min, wg_sum}

fn record(lid: u32, count: u32, live: bool) {
  let nmax = wg_max(lid, count);
  let nmin = wg_min(lid, select(0xffffffffu, count, live));
  let nsum = wg_sum(lid, count);
  if (lid == 0u) {
    st::max_word(st::S_NBR_MAX, nmax);
    st::min_word(st::S_NBR_MIN, nmin);
    st::add_wide(st::S_NBR_SUM, nsum);
  }
}
