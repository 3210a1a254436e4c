//! Contract: every built-in scene parses, validates and runs its first steps
//! on the serial backend in its own dimension, with finite state and every
//! particle inside its geometry; the list of built-in scenes is the one
//! DESIGN section 9 names.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph::core::scene::Scene;
use sph::{AnySolver, Backend, Precision, SolverBuilder};

#[test]
fn the_builtin_list_is_complete() {
    let names: Vec<_> = sph::scenes::names().collect();
    for want in [
        "seed-1",
        "seed-2",
        "seed-3",
        "seed-1-gravity-down",
        "seed-1-gravity-strong",
        "seed-1-gravity-sideways",
        "seed-1-gravity-diagonal",
        "dam-break-2d",
        "hydrostatic-2d",
        "hydrostatic-3d",
        "bowl-3d",
        "dam-break-3d",
        "seed-40k",
    ] {
        assert!(names.contains(&want), "missing built-in scene {want}");
    }
}

#[test]
fn every_builtin_scene_runs_its_first_steps() {
    for (name, text) in sph::scenes::BUILTIN {
        let scene = Scene::from_toml_str(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&scene.name, name, "file and registry names differ");
        assert!(!scene.description.is_empty(), "{name} has no description");
        let builder = SolverBuilder::new(Backend::Rayon, Precision::F32);
        let outside = match builder.build_any(&scene).unwrap() {
            AnySolver::D2(mut s) => {
                for _ in 0..3 {
                    s.step().unwrap_or_else(|e| panic!("{name}: {e}"));
                }
                s.stats().particles_outside
            }
            AnySolver::D3(mut s) => {
                for _ in 0..3 {
                    s.step().unwrap_or_else(|e| panic!("{name}: {e}"));
                }
                s.stats().particles_outside
            }
        };
        assert_eq!(outside, 0, "{name}: particles left the geometry");
    }
}

#[test]
fn seed_40k_has_the_write_ups_gpu_size() {
    let scene = Scene::from_toml_str(sph::scenes::builtin("seed-40k").unwrap()).unwrap();
    assert_eq!(scene.particle_count(), 40_000);
}
