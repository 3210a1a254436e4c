//! Contract: the rayon backend's results are bitwise identical to the serial
//! backend's, for the same scene and precision, whatever the number of
//! threads. Both run the same per-particle functions over the same fixed
//! chunks; reductions are maxima or fixed-order sums. Checked on the seed
//! scenes and dam-break-2d over 500 steps with 1, 2 and 7 threads in f32 and
//! f64, and on random small scenes covering every physics choice, errors
//! included (`sph_test_support::scenes`, the wide space).

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use proptest::prelude::*;
use sph::core::Snapshot;
use sph::core::scene::Scene;
use sph::{Backend, Precision, SolverBuilder};
use sph_test_support::compare::bits;
use sph_test_support::scenes::{SceneSpace, scenes};

/// The serial backend in `precision`.
fn serial(precision: Precision) -> SolverBuilder {
    SolverBuilder::new(Backend::Serial, precision)
}

/// The rayon backend in `precision` on a pool of `threads`.
fn rayon(precision: Precision, threads: usize) -> SolverBuilder {
    SolverBuilder::new(Backend::Rayon, precision).threads(threads)
}

/// Runs `steps` steps and returns the snapshot, or the error's text.
fn run<const D: usize>(
    scene: &Scene,
    builder: &SolverBuilder,
    steps: u64,
) -> Result<Snapshot<D>, String> {
    let mut s = builder.build::<D>(scene).map_err(|e| e.to_string())?;
    for _ in 0..steps {
        s.step().map_err(|e| e.to_string())?;
    }
    s.snapshot().map_err(|e| e.to_string())
}

fn parity<const D: usize>(scene: &Scene, precision: Precision, steps: u64) {
    let serial = run::<D>(scene, &serial(precision), steps);
    for threads in [1, 2, 7] {
        let rayon = run::<D>(scene, &rayon(precision, threads), steps);
        match (&serial, &rayon) {
            (Ok(a), Ok(b)) => assert!(
                bits(a) == bits(b),
                "{} {precision:?}: rayon({threads}) differs from serial",
                scene.name,
            ),
            (a, b) => assert_eq!(
                a.as_ref().err(),
                b.as_ref().err(),
                "{}: outcomes differ",
                scene.name
            ),
        }
    }
    assert!(
        serial.is_ok(),
        "{} {precision:?} failed: {:?}",
        scene.name,
        serial.err()
    );
}

fn builtin(name: &str) -> Scene {
    Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap()
}

#[test]
fn seed_scenes_and_dam_break_are_bitwise_identical_for_500_steps() {
    for name in ["seed-1", "seed-2", "seed-3", "dam-break-2d"] {
        let scene = builtin(name);
        parity::<2>(&scene, Precision::F32, 500);
        parity::<2>(&scene, Precision::F64, 500);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_small_scenes_are_bitwise_identical(scene in scenes::<2>(SceneSpace::wide()), threads in 1usize..8) {
        scene.validate().unwrap();
        let a = run::<2>(&scene, &serial(Precision::F64), 40);
        let b = run::<2>(&scene, &rayon(Precision::F64, threads), 40);
        prop_assert_eq!(a.as_ref().map(bits).map_err(Clone::clone), b.as_ref().map(bits).map_err(Clone::clone));
    }

    #[test]
    fn random_small_scenes_are_bitwise_identical_3d(scene in scenes::<3>(SceneSpace::wide()), threads in 1usize..8) {
        scene.validate().unwrap();
        let a = run::<3>(&scene, &serial(Precision::F32), 20);
        let b = run::<3>(&scene, &rayon(Precision::F32, threads), 20);
        prop_assert_eq!(a.as_ref().map(bits).map_err(Clone::clone), b.as_ref().map(bits).map_err(Clone::clone));
    }
}
