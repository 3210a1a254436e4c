// Opens an iterated group (one thread): no iteration taken, not done, the
// residual sum cleared.
#import sph::status as st

@compute @workgroup_size(1)
fn main() {
  if (st::halted()) {
    return;
  }
  st::set_word(st::S_ITER_COUNT, 0u);
  st::set_word(st::S_ITER_DONE, 0u);
  st::clear_wide(st::S_ITER_RESIDUAL);
}
