//! A scene file as `sph run` reads it: lines starting `#set ` are `--set`
//! overrides, the rest is the file. A scene the pipeline accepts is built
//! (serial, f64) and takes a step. Any panic is a bug: the pipeline
//! returns a scene or an error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sph::{AnySolver, Backend, Precision, SolverBuilder};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let sets: Vec<String> = text
        .lines()
        .filter_map(|l| l.strip_prefix("#set "))
        .map(str::to_owned)
        .collect();
    let Ok(scene) = sph_cli::load_scene("fuzz.toml", text, &sets, 20_000) else {
        return;
    };
    if scene.particle_count() > 2_000 {
        return;
    }
    if let Ok(solver) = SolverBuilder::new(Backend::Serial, Precision::F64).build_any(&scene) {
        match solver {
            AnySolver::D2(mut s) => {
                let _ = s.step();
            }
            AnySolver::D3(mut s) => {
                let _ = s.step();
            }
        }
    }
});
