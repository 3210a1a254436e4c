//! Contract: the rayon backend's results are bitwise identical to the serial
//! backend's, for the same scene and precision, whatever the number of
//! threads. Both run the same per-particle functions over the same fixed
//! chunks; reductions are maxima or fixed-order sums. Checked on the seed
//! scenes and dam-break-2d over 500 steps with 1, 2 and 7 threads in f32 and
//! f64, and on random small scenes covering every physics choice, errors
//! included.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use proptest::prelude::*;
use sph::core::eos::EosSpec;
use sph::core::geometry::SdfSpec;
use sph::core::kernels::KernelKind;
use sph::core::scene::{
    BoundaryModel, DensitySpec, Guard, PressureForm, Scene, TimeStep, ViscositySpec, WallFriction,
    WallLayers,
};
use sph::core::{Real, Snapshot, Solver};
use sph::cpu::{CpuSolver, Rayon, Serial};

/// Runs `steps` steps and returns the snapshot, or the error's text.
fn run<T: Real, const D: usize, X: sph::cpu::Executor>(
    scene: &Scene,
    exec: X,
    steps: u64,
) -> Result<Snapshot<D>, String> {
    let mut s = CpuSolver::<T, D, X>::new(scene, exec).map_err(|e| e.to_string())?;
    for _ in 0..steps {
        s.step().map_err(|e| e.to_string())?;
    }
    s.snapshot().map_err(|e| e.to_string())
}

/// Bitwise comparison (`f64::to_bits`), so that even -0.0 against 0.0 fails.
fn bits<const D: usize>(s: &Snapshot<D>) -> Vec<u64> {
    let mut out = Vec::new();
    for k in 0..s.len() {
        out.extend(
            s.positions[k]
                .iter()
                .chain(s.velocities[k].iter())
                .map(|v| v.to_bits()),
        );
        out.push(s.densities[k].to_bits());
        out.push(s.pressures[k].to_bits());
    }
    out.push(s.time.to_bits());
    out
}

fn parity<T: Real, const D: usize>(scene: &Scene, steps: u64) {
    let serial = run::<T, D, _>(scene, Serial, steps);
    for threads in [1, 2, 7] {
        let rayon = run::<T, D, _>(scene, Rayon::with_threads(threads).unwrap(), steps);
        match (&serial, &rayon) {
            (Ok(a), Ok(b)) => assert!(
                bits(a) == bits(b),
                "{} {}: rayon({threads}) differs from serial",
                scene.name,
                T::NAME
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
        "{} {} failed: {:?}",
        scene.name,
        T::NAME,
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
        parity::<f32, 2>(&scene, 500);
        parity::<f64, 2>(&scene, 500);
    }
}

/// Random valid scenes: a block of at most 6^D particles in a unit tank,
/// every kernel, EOS, pressure form, viscosity, boundary model, time
/// stepping and density (summed or continuity), random initial velocity.
fn small_scene<const D: usize>() -> impl Strategy<Value = Scene> {
    let kernel = || {
        prop::sample::select(vec![
            KernelKind::Spiky,
            KernelKind::Poly6,
            KernelKind::CubicSpline,
            KernelKind::WendlandC2,
        ])
    };
    let lap = prop::sample::select(vec![
        KernelKind::Viscosity,
        KernelKind::Poly6,
        KernelKind::CubicSpline,
        KernelKind::WendlandC2,
    ]);
    let eos = prop_oneof![
        (1.0..100.0f64, any::<bool>()).prop_map(|(stiffness, clamp_negative)| EosSpec::Linear {
            stiffness,
            clamp_negative
        }),
        (
            5.0..20.0f64,
            prop::sample::select(vec![1.0, 7.0]),
            any::<bool>()
        )
            .prop_map(|(sound_speed, gamma, clamp_negative)| EosSpec::Tait {
                sound_speed,
                gamma,
                clamp_negative
            }),
    ];
    let visc = prop_oneof![
        Just(ViscositySpec::None),
        (0.0..0.1f64).prop_map(|mu| ViscositySpec::Mueller { mu }),
        (0.0..0.2f64, 0.0..0.2f64)
            .prop_map(|(alpha, beta)| ViscositySpec::Monaghan { alpha, beta }),
    ];
    let model = prop_oneof![
        Just(BoundaryModel::None),
        (10.0..1000.0f64, 0.01..0.05f64).prop_map(|(stiffness, particle_radius)| {
            BoundaryModel::Penalty {
                stiffness,
                particle_radius,
            }
        }),
        (16usize..256, prop::sample::select(WallLayers::ALL.to_vec()))
            .prop_map(|(resolution, layers)| BoundaryModel::DensityMap { resolution, layers }),
    ];
    let step = prop_oneof![
        (1e-5..1e-3f64).prop_map(|dt| TimeStep::Fixed { dt }),
        Just(TimeStep::Cfl {
            lambda_v: 0.4,
            lambda_f: 0.25,
            lambda_nu: 0.125,
            dt_min: 1e-9,
            dt_max: 1e-3
        }),
    ];
    (
        (
            proptest::array::uniform::<_, D>(0.1..0.3f64),
            proptest::array::uniform::<_, D>(2u64..7),
            0.05..0.1f64,
            1.2..3.0f64,
            proptest::array::uniform::<_, D>(-0.5..0.5f64),
        ),
        (
            kernel(),
            kernel(),
            lap,
            eos,
            any::<bool>(),
            visc,
            proptest::array::uniform::<_, D>(-10.0..10.0f64),
        ),
        (
            model,
            prop::option::of(0.0..0.01f64),
            step,
            1u64..20,
            prop::option::of((0.0..0.2f64, any::<bool>())),
            prop::option::of(-7.0..-2.0f64),
        ),
    )
        .prop_map(|(b, ph, t)| {
            let mut s =
                Scene::from_toml_str(include_str!("../sph-core/tests/data/minimal_2d.toml"))
                    .unwrap();
            s.dimension = D;
            s.fluid[0].origin = b.0.to_vec();
            s.fluid[0].counts = b.1.to_vec();
            s.fluid[0].spacing = b.2;
            s.fluid[0].velocity = Some(b.4.to_vec());
            s.physics.smoothing_length = b.2 * b.3;
            s.physics.kernels.density = ph.0;
            s.physics.kernels.pressure = ph.1;
            s.physics.kernels.viscosity = ph.2;
            s.physics.eos = ph.3;
            s.physics.pressure_form = if ph.4 {
                PressureForm::Symmetric
            } else {
                PressureForm::Seed
            };
            s.physics.viscosity = ph.5;
            s.physics.gravity = ph.6.to_vec();
            s.boundary.geometry = SdfSpec::InsideBox {
                center: vec![0.5; D],
                half_extents: vec![0.5; D],
            };
            s.boundary.model = t.0;
            // Wall friction (density map only), nu from 1e-7 to 1e-2.
            s.boundary.friction =
                t.5.filter(|_| matches!(t.0, BoundaryModel::DensityMap { .. }))
                    .map(|e| WallFriction::Spalding {
                        kinematic_viscosity: 10f64.powf(e),
                    });
            s.boundary.guard = t.1.map(|margin| Guard { margin });
            s.time.step = t.2;
            s.numerics.reorder_every = t.3;
            s.physics.density = t.4.map_or(DensitySpec::Summation, |(delta, dissipative)| {
                DensitySpec::Continuity { delta, dissipative }
            });
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_small_scenes_are_bitwise_identical(scene in small_scene::<2>(), threads in 1usize..8) {
        scene.validate().unwrap();
        let a = run::<f64, 2, _>(&scene, Serial, 40);
        let b = run::<f64, 2, _>(&scene, Rayon::with_threads(threads).unwrap(), 40);
        prop_assert_eq!(a.as_ref().map(bits).map_err(Clone::clone), b.as_ref().map(bits).map_err(Clone::clone));
    }

    #[test]
    fn random_small_scenes_are_bitwise_identical_3d(scene in small_scene::<3>(), threads in 1usize..8) {
        scene.validate().unwrap();
        let a = run::<f32, 3, _>(&scene, Serial, 20);
        let b = run::<f32, 3, _>(&scene, Rayon::with_threads(threads).unwrap(), 20);
        prop_assert_eq!(a.as_ref().map(bits).map_err(Clone::clone), b.as_ref().map(bits).map_err(Clone::clone));
    }
}
