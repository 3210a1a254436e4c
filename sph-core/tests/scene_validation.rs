//! Contract: a scene survives a TOML round trip unchanged (any scene value,
//! valid or not), and every invalid scene is rejected with a message that
//! names the offending field: parse errors (syntax, unknown key, wrong type,
//! unknown enum string) with line and key, validation errors with the field
//! path, all problems of a scene at once.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::support;

use proptest::prelude::*;
use sph_core::eos::EosSpec;
use sph_core::kernels::KernelKind;
use sph_core::scene::{
    BoundaryModel, DensitySpec, FluidBlock, Guard, Kernels, ParticleVolume, PressureForm, Scene,
    SceneError, TimeStep, ViscositySpec, WallFriction, WallLayers,
};
use support::{point, tree};

const MINIMAL: &str = include_str!("data/minimal_2d.toml");

fn replace(from: &str, to: &str) -> String {
    assert!(
        MINIMAL.contains(from),
        "test set-up: `{from}` not in the minimal scene"
    );
    MINIMAL.replacen(from, to, 1)
}

fn error_of(text: &str) -> String {
    match Scene::from_toml_str(text) {
        Ok(_) => panic!("scene accepted but should not be:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_support_within_the_neighbour_bound_is_valid() {
    // 56 spacings in 2D: about 9,850 neighbours, under MAX_NEIGHBOURS.
    let text = replace("smoothing_length = 0.2", "smoothing_length = 5.6");
    assert!(Scene::from_toml_str(&text).is_ok());
    assert_eq!(sph_core::scene::MAX_NEIGHBOURS, 10_000.0);
}

#[test]
fn minimal_scene_is_valid() {
    let scene = Scene::from_toml_str(MINIMAL).unwrap();
    assert_eq!(scene.particle_count(), 16);
}

/// (what is wrong, scene text, a fragment the message must contain).
fn invalid_scenes() -> Vec<(&'static str, String, &'static str)> {
    vec![
        (
            "negative h",
            replace("smoothing_length = 0.2", "smoothing_length = -0.2"),
            "physics.smoothing_length: must be finite and > 0, got -0.2",
        ),
        (
            "zero h",
            replace("smoothing_length = 0.2", "smoothing_length = 0.0"),
            "physics.smoothing_length",
        ),
        (
            // 60 spacings: about 11,300 neighbours a particle, which also
            // made resolving the shift's lattice bound run for hours.
            "a support of thousands of neighbours",
            replace("smoothing_length = 0.2", "smoothing_length = 6.0"),
            "physics.smoothing_length: the support spans 60 times the finest fluid spacing (0.1): about 11310 neighbours",
        ),
        (
            "zero spacing",
            replace("spacing = 0.1", "spacing = 0.0"),
            "fluid[0].spacing: must be finite and > 0, got 0",
        ),
        (
            "negative spacing",
            replace("spacing = 0.1", "spacing = -0.1"),
            "fluid[0].spacing: must be finite and > 0, got -0.1",
        ),
        (
            "NaN density",
            replace("rest_density = 1000.0", "rest_density = nan"),
            "physics.rest_density: must be finite and > 0, got NaN",
        ),
        (
            "infinite gravity",
            replace("gravity = [0.0, -9.81]", "gravity = [0.0, -inf]"),
            "physics.gravity[1]",
        ),
        (
            "unknown key",
            replace("spacing = 0.1", "spacing = 0.1\nspcing = 0.1"),
            "unknown field `spcing`",
        ),
        (
            "unknown top-level key",
            format!("colour = \"blue\"\n{MINIMAL}"),
            "unknown field `colour`",
        ),
        (
            "3-vector in 2D",
            replace("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81, 0.0]"),
            "physics.gravity: must have 2 entries for a 2D scene, got 3",
        ),
        (
            "origin of wrong length",
            replace("origin = [0.1, 0.1]", "origin = [0.1]"),
            "fluid[0].origin: must have 2 entries",
        ),
        (
            "fluid outside container",
            replace("origin = [0.1, 0.1]", "origin = [1.8, 0.1]"),
            "fluid[0]: 8 particle(s) start outside the boundary geometry",
        ),
        (
            "unknown kernel",
            replace("density = \"cubic-spline\"", "density = \"spikey\""),
            "unknown variant `spikey`",
        ),
        (
            "unknown eos",
            replace("type = \"tait\"", "type = \"ideal-gas\""),
            "unknown variant `ideal-gas`",
        ),
        (
            "dimension 4",
            replace("dimension = 2", "dimension = 4"),
            "dimension: must be 2 or 3, got 4",
        ),
        (
            "zero count",
            replace("counts = [4, 4]", "counts = [0, 4]"),
            "fluid[0].counts[0]: must be >= 1, got 0",
        ),
        (
            "negative count",
            replace("counts = [4, 4]", "counts = [-4, 4]"),
            "counts",
        ),
        (
            "no fluid",
            replace(
                "[[fluid]]\norigin = [0.1, 0.1]\ncounts = [4, 4]\nspacing = 0.1\n",
                "fluid = []\n",
            ),
            "fluid: must hold at least one block",
        ),
        (
            "singular density kernel",
            replace("density = \"cubic-spline\"", "density = \"viscosity\""),
            "physics.kernels.density: `viscosity` is singular at r = 0",
        ),
        (
            "viscosity kernel without Laplacian",
            replace("viscosity = \"viscosity\"", "viscosity = \"spiky\""),
            "physics.kernels.viscosity: `spiky` has no Laplacian",
        ),
        (
            "negative dt",
            replace("dt = 1e-4", "dt = -1e-4"),
            "time.step.dt: must be finite and > 0",
        ),
        (
            "gamma below 1",
            replace("gamma = 7.0", "gamma = 0.5"),
            "physics.eos.gamma: must be in [1, 20], got 0.5",
        ),
        (
            "container of negative size",
            replace("half_extents = [1.0, 1.0]", "half_extents = [1.0, -1.0]"),
            "boundary.geometry.half_extents[1]: must be finite and > 0, got -1",
        ),
        (
            "CFL bounds reversed",
            replace(
                "step = { type = \"fixed\", dt = 1e-4 }",
                "step = { type = \"cfl\", dt_min = 1e-3, dt_max = 1e-5 }",
            ),
            "time.step.dt_max: must be >= dt_min",
        ),
        (
            "missing [time]",
            MINIMAL[..MINIMAL.find("[time]").unwrap()].to_string(),
            "missing field `time`",
        ),
        (
            "mass and density",
            replace(
                "spacing = 0.1",
                "spacing = 0.1\nmass = 1.0\ndensity = 1000.0",
            ),
            "fluid[0].mass: give at most one",
        ),
        (
            "mass and the kernel-sum volume",
            replace(
                "spacing = 0.1",
                "spacing = 0.1\nmass = 1.0\nvolume = \"kernel-sum\"",
            ),
            "fluid[0].volume: applies only without `mass`",
        ),
        (
            "unknown volume",
            replace("spacing = 0.1", "spacing = 0.1\nvolume = \"voronoi\""),
            "unknown variant `voronoi`, expected `cell` or `kernel-sum`",
        ),
        (
            "syntax error",
            replace("counts = [4, 4]", "counts = [4, 4"),
            "line 8",
        ),
        (
            "string for a number",
            replace("spacing = 0.1", "spacing = \"0.1\""),
            "spacing",
        ),
        (
            "zero output cadence",
            format!("{MINIMAL}\n[output]\nevery = 0\n"),
            "output.every: must be >= 1",
        ),
        (
            "zero penalty radius",
            replace(
                "model = { type = \"density-map\" }",
                "model = { type = \"penalty\", stiffness = 100.0, particle_radius = 0.0 }",
            ),
            "boundary.model.particle_radius",
        ),
        (
            "negative viscosity",
            replace("mu = 0.01", "mu = -0.01"),
            "physics.viscosity.mu: must be finite and >= 0",
        ),
        (
            "diffusion out of range",
            replace(
                "viscosity = { type = \"mueller\", mu = 0.01 }",
                "viscosity = { type = \"mueller\", mu = 0.01 }\ndensity = { type = \"continuity\", delta = 1.5 }",
            ),
            "physics.density.delta: must be in [0, 1] (0.1 is usual), got 1.5",
        ),
        (
            "unknown density model",
            replace(
                "viscosity = { type = \"mueller\", mu = 0.01 }",
                "viscosity = { type = \"mueller\", mu = 0.01 }\ndensity = { type = \"pde\" }",
            ),
            "unknown variant `pde`",
        ),
        (
            "unknown wall layers",
            replace(
                "model = { type = \"density-map\" }",
                "model = { type = \"density-map\", layers = \"sheets\" }",
            ),
            "unknown variant `sheets`, expected `continuum` or `fluid-spacing`",
        ),
        (
            "dissipative not a bool",
            replace(
                "viscosity = { type = \"mueller\", mu = 0.01 }",
                "viscosity = { type = \"mueller\", mu = 0.01 }\ndensity = { type = \"continuity\", dissipative = 1 }",
            ),
            "invalid type: integer `1`, expected a boolean",
        ),
        (
            "friction with penalty walls",
            replace(
                "model = { type = \"density-map\" }",
                "model = { type = \"penalty\", stiffness = 100.0, particle_radius = 0.05 }\nfriction = { type = \"spalding\", kinematic_viscosity = 1e-6 }",
            ),
            "boundary.friction: wall friction spreads the wall's stress by the density map's kernel share",
        ),
        (
            "negative friction viscosity",
            replace(
                "model = { type = \"density-map\" }",
                "model = { type = \"density-map\" }\nfriction = { type = \"spalding\", kinematic_viscosity = -1e-6 }",
            ),
            "boundary.friction.kinematic_viscosity: must be finite and > 0, got -1e-6",
        ),
        (
            "unknown friction law",
            replace(
                "model = { type = \"density-map\" }",
                "model = { type = \"density-map\" }\nfriction = { type = \"manning\", n = 0.01 }",
            ),
            "unknown variant `manning`, expected `spalding`",
        ),
        (
            "unknown key in geometry",
            replace(
                "half_extents = [1.0, 1.0] }",
                "half_extents = [1.0, 1.0], radius = 2.0 }",
            ),
            "unknown field `radius`",
        ),
        (
            "state equation without an equation of state",
            replace(
                "eos = { type = \"tait\", sound_speed = 20.0, gamma = 7.0 }\n",
                "",
            ),
            "physics.eos: missing: the state-equation pressure needs an equation of state",
        ),
        (
            "dfsph with an equation of state",
            replace(
                "viscosity = { type = \"mueller\", mu = 0.01 }",
                "viscosity = { type = \"mueller\", mu = 0.01 }\npressure = { type = \"dfsph\" }",
            ),
            "physics.eos: is not used by [physics.pressure] type = \"dfsph\"",
        ),
        (
            "dfsph with artificial viscosity",
            dfsph(
                "viscosity = { type = \"mueller\", mu = 0.01 }",
                "viscosity = { type = \"monaghan\", alpha = 0.1 }",
            ),
            "physics.viscosity: `monaghan` is not used by [physics.pressure] type = \"dfsph\"",
        ),
        (
            "dfsph with the seed's pressure form",
            dfsph(
                "viscosity = { type = \"mueller\", mu = 0.01 }",
                "viscosity = { type = \"mueller\", mu = 0.01 }\npressure_form = \"seed\"",
            ),
            "physics.pressure_form: `seed` is not used",
        ),
        (
            "dfsph with the continuity density's diffusion",
            dfsph(
                "viscosity = { type = \"mueller\", mu = 0.01 }",
                "viscosity = { type = \"mueller\", mu = 0.01 }\ndensity = { type = \"continuity\" }",
            ),
            "physics.density.delta: DFSPH transports density by its pressure system's own divergence, without diffusion",
        ),
        (
            "dfsph with a pressure kernel other than the density's",
            dfsph("pressure = \"cubic-spline\"", "pressure = \"spiky\""),
            "physics.kernels.pressure: DFSPH's pressure force takes the density kernel's gradient",
        ),
        (
            "dfsph tolerance out of range",
            dfsph(
                "type = \"dfsph\"",
                "type = \"dfsph\", max_density_error = 0.5",
            ),
            "physics.pressure.max_density_error: must be in (0, 0.1]",
        ),
        (
            "dfsph without iterations",
            dfsph("type = \"dfsph\"", "type = \"dfsph\", max_iterations = 0"),
            "physics.pressure.max_iterations: must be >= 1, got 0",
        ),
        (
            "unknown linear solver",
            dfsph(
                "type = \"dfsph\"",
                "type = \"dfsph\", linear_solver = \"gmres\"",
            ),
            "unknown variant `gmres`",
        ),
    ]
}

/// The minimal scene as DFSPH (no equation of state), with `from`
/// replaced by `to`.
fn dfsph(from: &str, to: &str) -> String {
    let text = replace(
        "eos = { type = \"tait\", sound_speed = 20.0, gamma = 7.0 }",
        "pressure = { type = \"dfsph\" }",
    );
    assert!(
        text.contains(from),
        "test set-up: `{from}` not in the DFSPH scene"
    );
    text.replacen(from, to, 1)
}

#[test]
fn a_dfsph_scene_is_valid_and_resolves_to_its_scheme() {
    let text = dfsph(
        "type = \"dfsph\"",
        "type = \"dfsph\", linear_solver = \"bicgstab\"",
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let model = sph_core::model::Model::<f64, 2>::new(&scene).unwrap();
    assert_eq!(model.scheme.name(), "dfsph");
    assert!(
        model.pressure.eos.is_none(),
        "DFSPH computes no equation of state"
    );
    assert_eq!(model.sound_speed, 0.0);
    assert_eq!(model.pressure.form, PressureForm::Symmetric);
    // The defaults of [physics.pressure].
    let sph_core::model::SchemeKind::Dfsph(d) = model.scheme else {
        panic!("not DFSPH");
    };
    assert_eq!(
        (
            d.max_density_error,
            d.max_divergence_error,
            d.max_iterations
        ),
        (1e-3, 1e-3, 1000)
    );
    // A round trip keeps it.
    let again = Scene::from_toml_str(&scene.to_toml_string().unwrap()).unwrap();
    assert_eq!(again, scene);
}

#[test]
fn invalid_scenes_are_rejected_naming_the_field() {
    let cases = invalid_scenes();
    assert!(cases.len() >= 15);
    for (what, text, fragment) in cases {
        let message = error_of(&text);
        assert!(
            message.contains(fragment),
            "{what}: message does not contain `{fragment}`:\n{message}"
        );
    }
}

#[test]
fn parse_errors_give_line_and_column() {
    let message = error_of(&replace("spacing = 0.1", "spcing = 0.1"));
    assert!(message.contains("line 8, column 1"), "{message}");
}

#[test]
fn all_problems_are_reported_at_once() {
    let text = replace("spacing = 0.1", "spacing = -0.1")
        .replacen("smoothing_length = 0.2", "smoothing_length = 0.0", 1)
        .replacen("dt = 1e-4", "dt = 0.0", 1);
    let Err(SceneError::Invalid(problems)) = Scene::from_toml_str(&text) else {
        panic!("expected validation problems");
    };
    let paths: Vec<_> = problems.0.iter().map(|p| p.path.as_str()).collect();
    assert_eq!(
        paths,
        [
            "fluid[0].spacing",
            "physics.smoothing_length",
            "time.step.dt"
        ]
    );
}

fn kernel() -> impl Strategy<Value = KernelKind> {
    prop::sample::select(KernelKind::ALL.to_vec())
}

fn scene_with<const D: usize>() -> impl Strategy<Value = Scene> {
    let block = (
        point::<D>(2.0),
        proptest::array::uniform::<_, D>(1u64..50),
        1e-3..1.0f64,
        prop::option::of(1e-3..10.0f64),
        prop::option::of(point::<D>(1.0)),
        any::<bool>(),
    )
        .prop_map(|(o, c, spacing, mass, v, kernel_sum)| FluidBlock {
            origin: o.to_vec(),
            counts: c.to_vec(),
            spacing,
            mass,
            density: None,
            // The kernel-sum volume applies only without a mass.
            volume: if kernel_sum && mass.is_none() {
                ParticleVolume::KernelSum
            } else {
                ParticleVolume::Cell
            },
            velocity: v.map(|v| v.to_vec()),
            flow: None,
        });
    let eos = prop_oneof![
        (1e-3..1e3f64, any::<bool>()).prop_map(|(stiffness, clamp_negative)| EosSpec::Linear {
            stiffness,
            clamp_negative
        }),
        (1e-3..1e3f64, 1.0..10.0f64, any::<bool>()).prop_map(
            |(sound_speed, gamma, clamp_negative)| EosSpec::Tait {
                sound_speed,
                gamma,
                clamp_negative
            }
        ),
    ];
    let viscosity = prop_oneof![
        Just(ViscositySpec::None),
        (0.0..10.0f64).prop_map(|mu| ViscositySpec::Mueller { mu }),
        (0.0..1e-2f64).prop_map(|nu| ViscositySpec::Morris { nu }),
        (0.0..1.0f64, 0.0..1.0f64)
            .prop_map(|(alpha, beta)| ViscositySpec::Monaghan { alpha, beta }),
    ];
    let model = prop_oneof![
        Just(BoundaryModel::None),
        (1.0..1e4f64, 1e-3..1.0f64).prop_map(|(stiffness, particle_radius)| {
            BoundaryModel::Penalty {
                stiffness,
                particle_radius,
            }
        }),
        (
            16usize..4096,
            prop::sample::select(WallLayers::ALL.to_vec())
        )
            .prop_map(|(resolution, layers)| BoundaryModel::DensityMap { resolution, layers }),
    ];
    let step = prop_oneof![
        (1e-6..1.0f64).prop_map(|dt| TimeStep::Fixed { dt }),
        (
            0.01..1.0f64,
            0.01..1.0f64,
            0.01..1.0f64,
            0.01..1.0f64,
            1e-8..1e-4f64,
            1e-4..1.0f64
        )
            .prop_map(
                |(lambda_v, lambda_f, lambda_nu, lambda_delta, dt_min, dt_max)| TimeStep::Cfl {
                    lambda_v,
                    lambda_f,
                    lambda_nu,
                    lambda_delta,
                    dt_min,
                    dt_max
                }
            ),
    ];
    (
        prop::collection::vec(block, 1..3),
        (
            1e-3..10.0f64,
            1e-3..1e4f64,
            point::<D>(10.0),
            (kernel(), kernel(), kernel()),
            eos,
            any::<bool>(),
            viscosity,
        ),
        (
            tree::<D>(),
            model,
            prop::option::of(0.0..1.0f64),
            prop::option::of(1e-8..1e-2f64),
        ),
        (
            1e-3..100.0f64,
            step,
            1u64..1000,
            1u64..1000,
            prop::option::of(1e-3..1e6f64),
            prop::option::of(0.0..1.0f64),
        ),
        "[a-z][a-z0-9-]{0,12}",
    )
        .prop_map(|(fluid, ph, b, t, name)| {
            let mut scene: Scene = toml::from_str(MINIMAL).unwrap();
            scene.name = name;
            scene.dimension = D;
            scene.fluid = fluid;
            scene.physics.smoothing_length = ph.0;
            scene.physics.rest_density = ph.1;
            scene.physics.gravity = ph.2.to_vec();
            scene.physics.kernels = Kernels {
                density: ph.3.0,
                pressure: ph.3.1,
                viscosity: ph.3.2,
            };
            scene.physics.eos = Some(ph.4);
            scene.physics.pressure_form = Some(if ph.5 {
                PressureForm::Symmetric
            } else {
                PressureForm::Seed
            });
            scene.physics.viscosity = ph.6;
            scene.physics.density = match t.5 {
                None => DensitySpec::Summation,
                Some(delta) => DensitySpec::Continuity {
                    delta,
                    dissipative: false,
                },
            };
            scene.boundary.geometry = b.0;
            scene.boundary.model = b.1;
            scene.boundary.guard = b.2.map(|margin| Guard { margin });
            scene.boundary.friction = b.3.map(|kinematic_viscosity| WallFriction::Spalding {
                kinematic_viscosity,
            });
            scene.time.duration = t.0;
            scene.time.step = t.1;
            scene.output.every = t.2;
            scene.numerics.reorder_every = t.3;
            scene.numerics.speed_limit = t.4;
            scene
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn toml_round_trip_is_lossless(scene in prop_oneof![scene_with::<2>(), scene_with::<3>()]) {
        let text = scene.to_toml_string().unwrap();
        let back: Scene = toml::from_str(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(back, scene, "{}", text);
    }
}
