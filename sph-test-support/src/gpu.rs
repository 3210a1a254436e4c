//! What a GPU test does where no Vulkan driver is found.
//!
//! On a newcomer's machine (a fresh Debian without Mesa's Vulkan driver)
//! the GPU tests are skipped, each test binary saying so once on the
//! terminal with the packages to install. Where the GPU is required, as in
//! CI (`.ci/run` sets [`REQUIRE_GPU`]), a missing driver fails the test.

use std::fmt::Display;
use std::io::Write;
use std::sync::Once;

/// The environment variable that makes a missing GPU a failure (any value
/// but empty or `0`).
pub const REQUIRE_GPU: &str = "SPH_REQUIRE_GPU";

/// Whether [`REQUIRE_GPU`] is set.
#[must_use]
pub fn required() -> bool {
    std::env::var(REQUIRE_GPU).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// `opened`'s device, or `None` (skip) with a notice where there is none
/// and the GPU is not [`required`]; panics, naming the error, where it is.
///
/// The notice goes straight to the process's stderr, past the test
/// harness's capture of `eprintln!`, so that a skip is seen even when every
/// test passes.
pub fn or_skip<T, E: Display>(opened: Result<T, E>, tests: &str) -> Option<T> {
    match opened {
        Ok(ctx) => Some(ctx),
        Err(e) if required() => {
            panic!("{tests}: the GPU is required ({REQUIRE_GPU} is set) but cannot be opened: {e}")
        }
        Err(e) => {
            static NOTICE: Once = Once::new();
            NOTICE.call_once(|| {
                let _ = writeln!(
                    std::io::stderr(),
                    "\n*** SKIPPED: {tests}: no usable GPU: {e}\n*** The GPU tests need a Vulkan \
                     driver; on Debian or Ubuntu: apt-get install mesa-vulkan-drivers libvulkan1\n\
                     *** ({REQUIRE_GPU}=1 makes this a failure, as in CI.)\n"
                );
            });
            None
        }
    }
}
