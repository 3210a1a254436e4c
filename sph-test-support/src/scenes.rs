//! Random small scenes over every physics choice a scene file can make.
//!
//! [`scenes`] draws from a [`SceneSpace`]: [`SceneSpace::wide`] reaches
//! every valid corner (violent starts, tiny and large steps, errors
//! included), for contracts that hold whatever happens (serial and rayon
//! bitwise equal, every shader composes); [`SceneSpace::smooth`] keeps to
//! short smooth runs, for contracts with tolerances (the GPU against serial
//! f32).

use proptest::prelude::*;
use sph_core::eos::EosSpec;
use sph_core::geometry::SdfSpec;
use sph_core::kernels::KernelKind;
use sph_core::scene::{
    BoundaryModel, DensitySpec, Guard, PressureForm, Scene, TimeStep, ViscositySpec, WallFriction,
    WallLayers,
};
use std::ops::Range;

/// The minimal valid 2D scene the random scenes start from.
pub const MINIMAL_2D: &str = include_str!("../../sph-core/tests/data/minimal_2d.toml");

/// Where random scenes are drawn from.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSpace {
    /// Particles per axis of the one fluid block.
    pub counts: Range<u64>,
    /// Lattice spacing.
    pub spacing: Range<f64>,
    /// The lower corner of the block (each axis).
    pub origin: Range<f64>,
    /// Support h in spacings.
    pub support: Range<f64>,
    /// The largest initial speed along each axis (0: at rest).
    pub velocity: f64,
    /// Gravity along each axis drawn from this range, or `None`: -9.81
    /// along y.
    pub gravity: Option<Range<f64>>,
    /// The linear law's stiffness.
    pub stiffness: Range<f64>,
    /// Tait's speed of sound.
    pub sound_speed: Range<f64>,
    /// Tait's exponents.
    pub gammas: Vec<f64>,
    /// Mueller's mu.
    pub mu: Range<f64>,
    /// Monaghan's alpha.
    pub alpha: Range<f64>,
    /// Monaghan's beta (an empty range: 0).
    pub beta: Range<f64>,
    /// Penalty stiffness and radius (empty ranges: 100 and 0.02).
    pub penalty: (Range<f64>, Range<f64>),
    /// Density-map table resolutions.
    pub resolutions: Range<usize>,
    /// The guard's margin (an empty range: 0).
    pub margin: Range<f64>,
    /// Fixed steps drawn from this range; and whether CFL steps are drawn
    /// too.
    pub fixed_dt: Range<f64>,
    /// Whether CFL steps are drawn too.
    pub cfl: bool,
    /// `numerics.reorder_every`.
    pub reorder_every: Range<u64>,
    /// Whether the tank is drawn as a box, a moved box or a box cut by a
    /// sphere (else always the unit box).
    pub shapes: bool,
}

impl SceneSpace {
    /// Every valid corner: violent starts and steps that blow up.
    #[must_use]
    pub fn wide() -> Self {
        Self {
            counts: 2..7,
            spacing: 0.05..0.1,
            origin: 0.1..0.3,
            support: 1.2..3.0,
            velocity: 0.5,
            gravity: Some(-10.0..10.0),
            stiffness: 1.0..100.0,
            sound_speed: 5.0..20.0,
            gammas: vec![1.0, 7.0],
            mu: 0.0..0.1,
            alpha: 0.0..0.2,
            beta: 0.0..0.2,
            penalty: (10.0..1000.0, 0.01..0.05),
            resolutions: 16..256,
            margin: 0.0..0.01,
            fixed_dt: 1e-5..1e-3,
            cfl: true,
            reorder_every: 1..20,
            shapes: false,
        }
    }

    /// Short smooth runs, for comparisons with tolerances: a block at rest
    /// in the corner of the tank under -9.81 along y, fixed steps of 1e-4,
    /// the tank drawn three ways (its faces flattened three ways by the
    /// walls' terms). In 3D at most 5 particles per axis.
    #[must_use]
    pub fn smooth<const D: usize>() -> Self {
        Self {
            counts: if D == 2 { 2..8 } else { 2..6 },
            spacing: 0.05..0.05,
            origin: 0.05..0.05,
            support: 1.3..2.5,
            velocity: 0.0,
            gravity: None,
            stiffness: 1.0..50.0,
            sound_speed: 5.0..20.0,
            gammas: vec![7.0],
            mu: 0.0..0.05,
            alpha: 0.0..0.1,
            beta: 0.0..0.0,
            penalty: (100.0..100.0, 0.02..0.02),
            resolutions: 256..257,
            margin: 0.0..0.0,
            fixed_dt: 1e-4..1e-4,
            cfl: false,
            reorder_every: 64..65,
            shapes: true,
        }
    }
}

/// Values of `r`, or its start where it is empty.
fn within(r: &Range<f64>) -> BoxedStrategy<f64> {
    if r.start < r.end {
        (r.start..r.end).boxed()
    } else {
        Just(r.start).boxed()
    }
}

/// Random valid scenes in dimension `D` from `space`: one block of fluid
/// in the unit tank, every kernel in each role, both equations of state
/// (clamped or not), both pressure forms, every viscosity, every boundary
/// model with its layers, wall friction (density map only), the guard,
/// fixed or CFL steps, summed or continuity density (dissipative or not).
pub fn scenes<const D: usize>(space: SceneSpace) -> impl Strategy<Value = Scene> {
    sph_core::constants::assert_dimension::<D>();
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
    let s = &space;
    let eos = prop_oneof![
        (within(&s.stiffness), any::<bool>()).prop_map(|(stiffness, clamp_negative)| {
            EosSpec::Linear {
                stiffness,
                clamp_negative,
            }
        }),
        (
            within(&s.sound_speed),
            prop::sample::select(s.gammas.clone()),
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
        within(&s.mu).prop_map(|mu| ViscositySpec::Mueller { mu }),
        (within(&s.alpha), within(&s.beta))
            .prop_map(|(alpha, beta)| ViscositySpec::Monaghan { alpha, beta }),
    ];
    let model = prop_oneof![
        Just(BoundaryModel::None),
        (within(&s.penalty.0), within(&s.penalty.1)).prop_map(|(stiffness, particle_radius)| {
            BoundaryModel::Penalty {
                stiffness,
                particle_radius,
            }
        }),
        (
            s.resolutions.clone(),
            prop::sample::select(WallLayers::ALL.to_vec())
        )
            .prop_map(|(resolution, layers)| BoundaryModel::DensityMap { resolution, layers }),
    ];
    let fixed = within(&s.fixed_dt).prop_map(|dt| TimeStep::Fixed { dt });
    let step = if s.cfl {
        prop_oneof![
            fixed,
            Just(TimeStep::Cfl {
                lambda_v: 0.4,
                lambda_f: 0.25,
                lambda_nu: 0.125,
                lambda_delta: 0.5,
                dt_min: 1e-9,
                dt_max: 1e-3
            }),
        ]
        .boxed()
    } else {
        fixed.boxed()
    };
    let gravity = match &s.gravity {
        Some(r) => proptest::collection::vec(within(r), D).boxed(),
        None => Just((0..D).map(|k| if k == 1 { -9.81 } else { 0.0 }).collect()).boxed(),
    };
    let velocity = if s.velocity > 0.0 {
        prop::option::of(proptest::collection::vec(-s.velocity..s.velocity, D)).boxed()
    } else {
        Just(None).boxed()
    };
    let shape = if s.shapes {
        (0..3usize).boxed()
    } else {
        Just(0).boxed()
    };
    let block = (
        proptest::collection::vec(s.counts.clone(), D),
        within(&s.spacing),
        proptest::collection::vec(within(&s.origin), D),
        within(&s.support),
        velocity,
    );
    let physics = (
        kernel(),
        kernel(),
        lap,
        eos,
        any::<bool>(),
        visc,
        gravity,
        prop::option::of((0.0..0.2f64, any::<bool>())),
    );
    let walls = (
        model,
        prop::option::of(within(&s.margin)),
        prop::option::of(-7.0..-2.0f64),
        shape,
        step,
        s.reorder_every.clone(),
    );
    (block, physics, walls).prop_map(|(b, ph, w)| {
        let mut s = Scene::from_toml_str(MINIMAL_2D).unwrap_or_else(|e| panic!("{e}"));
        s.name = "random".into();
        s.dimension = D;
        s.fluid[0].counts = b.0;
        s.fluid[0].spacing = b.1;
        s.fluid[0].origin = b.2;
        s.physics.smoothing_length = b.1 * b.3;
        s.fluid[0].velocity = b.4;
        s.physics.kernels.density = ph.0;
        s.physics.kernels.pressure = ph.1;
        s.physics.kernels.viscosity = ph.2;
        s.physics.eos = Some(ph.3);
        s.physics.pressure_form = Some(if ph.4 {
            PressureForm::Symmetric
        } else {
            PressureForm::Seed
        });
        s.physics.viscosity = ph.5;
        s.physics.gravity = ph.6;
        s.physics.density = ph.7.map_or(DensitySpec::Summation, |(delta, dissipative)| {
            DensitySpec::Continuity { delta, dissipative }
        });
        s.boundary.geometry = tank::<D>(w.3);
        s.boundary.model = w.0;
        s.boundary.guard = w.1.map(|margin| Guard { margin });
        // Wall friction (density map only), nu from 1e-7 (the law's log
        // layer) to 1e-2 (its viscous sublayer).
        s.boundary.friction =
            w.2.filter(|_| matches!(w.0, BoundaryModel::DensityMap { .. }))
                .map(|e| WallFriction::Spalding {
                    kinematic_viscosity: 10f64.powf(e),
                });
        s.time.step = w.4;
        s.numerics.reorder_every = w.5;
        s
    })
}

/// The relaxation test scheme's scene: a 12 x 12 block of spacing 0.05 in
/// the corner of the minimal scene's density-map tank, Wendland C2 with h
/// = 2.6 spacings (a positive definite kernel matrix, on which
/// Richardson's iteration converges).
#[must_use]
pub fn relaxation_block() -> Scene {
    let mut s = Scene::from_toml_str(MINIMAL_2D).unwrap_or_else(|e| panic!("{e}"));
    s.fluid[0].counts = vec![12, 12];
    s.fluid[0].spacing = 0.05;
    s.fluid[0].origin = vec![0.025, 0.025];
    s.physics.smoothing_length = 0.13;
    s.physics.kernels.density = KernelKind::WendlandC2;
    s
}

/// The tank `[0, 1]^D` as a box (`shape` 0), a moved box (1), or a box cut
/// by a sphere (2).
#[must_use]
pub fn tank<const D: usize>(shape: usize) -> SdfSpec {
    let unit = SdfSpec::InsideBox {
        center: vec![0.5; D],
        half_extents: vec![0.5; D],
    };
    match shape {
        0 => unit,
        1 => SdfSpec::Translate {
            offset: vec![0.1; D],
            shape: Box::new(SdfSpec::InsideBox {
                center: vec![0.4; D],
                half_extents: vec![0.5; D],
            }),
        },
        _ => SdfSpec::Intersection {
            of: vec![
                unit,
                SdfSpec::InsideSphere {
                    center: vec![0.5; D],
                    radius: if D == 2 { 0.75 } else { 0.9 },
                },
            ],
        },
    }
}

/// DFSPH's transported density, `physics.density = { type = "continuity",
/// delta = 0 }` (as hydrostatic-2d-dfsph ships it): the density carried
/// over the step by the pressure system's own divergence, without
/// diffusion.
pub const TRANSPORTED_DENSITY: DensitySpec = DensitySpec::Continuity {
    delta: 0.0,
    dissipative: false,
};

/// The built-in hydrostatic-2d-dfsph scene as a 20 x 10 tank of spacing
/// 0.05 at h = 4 spacings (where the Jacobi relaxation's eigenvalue is
/// 5.5), with the summed density (the shipped scene transports it; the
/// tests of the transported density set it back): DFSPH's small test
/// tank on every backend.
#[must_use]
pub fn small_dfsph_tank() -> Scene {
    let mut scene = Scene::from_toml_str(include_str!("../../scenes/hydrostatic-2d-dfsph.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    scene.physics.density = DensitySpec::Summation;
    let dx = 0.05;
    scene.fluid[0].counts = vec![20, 10];
    scene.fluid[0].spacing = dx;
    scene.fluid[0].origin = vec![0.5 * dx, 0.5 * dx];
    scene.physics.smoothing_length = 4.0 * dx;
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transported_density_is_the_shipped_dfsph_tanks() {
        let shipped = Scene::from_toml_str(include_str!("../../scenes/hydrostatic-2d-dfsph.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(shipped.physics.density, TRANSPORTED_DENSITY);
    }
}
