// Books the step in the status words (one thread): its dt into the log,
// the remaining time and damping, a landing on the time limit.
#import sph::status as st

@compute @workgroup_size(1)
fn main() {
  if (st::halted()) {
    return;
  }
  if (st::failed()) {
    st::set_word(st::S_HALT, st::HALT_FAILED);
    return;
  }
  let dt = st::f32_word(st::S_DT);
  let k = st::word(st::S_STEPS);
  st::set_f32_word(st::S_WORDS + k, dt);
  st::set_word(st::S_STEPS, k + 1u);
  st::set_f32_word(st::S_REMAINING, st::f32_word(st::S_REMAINING) - dt);
  st::set_f32_word(st::S_DAMP_LEFT, st::f32_word(st::S_DAMP_LEFT) - dt);
  if (st::word(st::S_LANDED) != 0u) {
    st::set_word(st::S_HALT, st::HALT_LANDED);
  }
}
