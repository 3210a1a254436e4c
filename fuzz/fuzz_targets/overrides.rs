//! `--set` overrides, one per line, applied to every built-in scene: each
//! gives a scene or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let sets: Vec<String> = text.lines().map(str::to_owned).collect();
    for (name, scene) in sph::scenes::BUILTIN {
        let _ = sph_cli::load_scene(name, scene, &sets, 20_000);
    }
});
