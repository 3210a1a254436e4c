// Ends an iterated group (one thread): its iterations are added to the
// step's, and the passes after it run again.
#import sph::status as st

@compute @workgroup_size(1)
fn main() {
  if (st::halted()) {
    return;
  }
  st::add_word(st::S_ITERATIONS, st::word(st::S_ITER_COUNT));
  st::add_wide(st::S_BATCH_ITERATIONS, st::word(st::S_ITER_COUNT));
  st::set_word(st::S_ITER_DONE, 0u);
  st::set_word(st::S_ITER_COUNT, 0u);
}
