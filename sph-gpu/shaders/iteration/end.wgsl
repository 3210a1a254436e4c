// Ends an iterated group (one thread): its iterations are added to the
// step's, and the passes after it run again. A group that has neither
// converged nor reached its most iterations when the recorded ones run
// out halts the batch for more (HALT_CONTINUE): the host records the rest
// of the step from the group on, its count kept.
#import sph::status as st

@compute @workgroup_size(1)
fn main() {
  if (st::halted()) {
    return;
  }
  if (!st::iteration_done()) {
    st::set_word(st::S_HALT, st::HALT_CONTINUE);
    return;
  }
  st::add_word(st::S_ITERATIONS, st::word(st::S_ITER_COUNT));
  st::add_wide(st::S_BATCH_ITERATIONS, st::word(st::S_ITER_COUNT));
  st::set_word(st::S_ITER_DONE, 0u);
  st::set_word(st::S_ITER_COUNT, 0u);
}
