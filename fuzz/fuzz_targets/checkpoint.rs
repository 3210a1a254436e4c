//! The checkpoint reader: any bytes give a checkpoint or an error, never a
//! panic and never an allocation sized by a corrupt count; what it accepts
//! encodes back to the same bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sph::core::checkpoint;

fuzz_target!(|data: &[u8]| {
    if let Ok(c) = checkpoint::decode(data) {
        assert_eq!(
            c.encode(),
            data,
            "a decoded checkpoint encodes to other bytes"
        );
    }
});
