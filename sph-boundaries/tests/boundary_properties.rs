//! Contract: the penalty force is zero for `phi >= r` and otherwise points
//! along `grad phi` with magnitude `k_s (r - phi)`; the density map's wall
//! share equals a brute-force Cartesian quadrature of the kernel over the
//! solid half-space (2D and 3D, every density kernel, walls at distance -h to
//! 1.2 h), is zero for `phi >= h`, and its derivative is the derivative of
//! that quadrature; the wall pressure pushes into the fluid; the guard leaves
//! every particle at `phi >= margin` with no velocity into the wall, and
//! reports when it acted. A half-space integral over the wrong side, a table
//! indexed off by one interval or a penalty with the seed's sign flipped
//! fails these.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::support;

use nalgebra::{SVector, Vector2, Vector3};
use proptest::prelude::*;
use sph_boundaries::{DensityMap, NonPenetrationGuard, Penalty, Walls};
use sph_core::geometry::{HalfSpace, Sdf};
use sph_core::kernels::{AnyKernel, Kernel, KernelKind};
use sph_core::scene::{BoundaryModel, PressureForm, Scene, WallLayers};
use support::{integrate, log_uniform, point, tree, unit_vector};

/// Kernels a density map can be built on (finite W at the centre).
fn density_kernels() -> impl Strategy<Value = KernelKind> {
    prop::sample::select(
        KernelKind::ALL
            .iter()
            .copied()
            .filter(|k| k.has_finite_centre())
            .collect::<Vec<_>>(),
    )
}

/// Brute force: the kernel centred at the origin integrated over the solid
/// `{y < -phi}` by nested Cartesian Gauss-Legendre quadrature whose inner
/// limits follow the support's boundary.
fn brute_force_2d(k: &AnyKernel<f64, 2>, phi: f64) -> f64 {
    let h = k.support();
    let top = (-phi).min(h);
    if top <= -h {
        return 0.0;
    }
    integrate(
        |y| {
            let x_max = (h * h - y * y).max(0.0).sqrt();
            integrate(|x| k.w((x * x + y * y).sqrt()), -x_max, x_max, 48)
        },
        -h,
        top,
        48,
    )
}

fn brute_force_3d(k: &AnyKernel<f64, 3>, phi: f64) -> f64 {
    let h = k.support();
    let top = (-phi).min(h);
    if top <= -h {
        return 0.0;
    }
    integrate(
        |y| {
            let x_max = (h * h - y * y).max(0.0).sqrt();
            integrate(
                |x| {
                    let z_max = (h * h - y * y - x * x).max(0.0).sqrt();
                    integrate(|z| k.w((x * x + y * y + z * z).sqrt()), -z_max, z_max, 6)
                },
                -x_max,
                x_max,
                6,
            )
        },
        -h,
        top,
        6,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn density_map_matches_brute_force_2d(kind in density_kernels(), h in log_uniform(1e-3, 1e3), s in -1.0..1.2f64) {
        let k = AnyKernel::<f64, 2>::new(kind, h).unwrap();
        let map = DensityMap::<f64, 2>::new(&k, 1.0, 1024).unwrap();
        let phi = s * h;
        let (table, brute) = (map.volume_fraction(phi), brute_force_2d(&k, phi));
        // The quadrature converges to ~1e-7 (the cubic spline's kink circle is
        // the worst); the table's Hermite error is ~1e-9. 1e-5 leaves margin.
        prop_assert!((table - brute).abs() < 1e-5, "{kind} h={h} phi/h={s}: table {table} vs brute force {brute}");
        let f32_map = DensityMap::<f32, 2>::new(&k, 1.0, 1024).unwrap();
        prop_assert!((f64::from(f32_map.volume_fraction(phi as f32)) - brute).abs() < 1e-5);
    }

    #[test]
    fn density_map_matches_brute_force_3d(kind in density_kernels(), h in log_uniform(1e-3, 1e3), s in -1.0..1.2f64) {
        let k = AnyKernel::<f64, 3>::new(kind, h).unwrap();
        let map = DensityMap::<f64, 3>::new(&k, 1.0, 1024).unwrap();
        let phi = s * h;
        let (table, brute) = (map.volume_fraction(phi), brute_force_3d(&k, phi));
        prop_assert!((table - brute).abs() < 1e-5, "{kind} h={h} phi/h={s}: table {table} vs brute force {brute}");
    }

    #[test]
    fn density_map_derivative_is_that_of_the_integral(kind in density_kernels(), h in log_uniform(1e-3, 1e3), s in -0.98..0.98f64) {
        // Central difference of the brute-force integral, step 1e-3 h:
        // truncation ~1e-6 relative; the tolerance is 1e-4 of the peak slope.
        let k = AnyKernel::<f64, 2>::new(kind, h).unwrap();
        let map = DensityMap::<f64, 2>::new(&k, 1.0, 1024).unwrap();
        let d = 1e-3 * h;
        let fd = (brute_force_2d(&k, s * h + d) - brute_force_2d(&k, s * h - d)) / (2.0 * d);
        let slope = map.volume_fraction_derivative(s * h);
        let peak = map.volume_fraction_derivative(0.0).abs();
        prop_assert!(slope <= 0.0);
        prop_assert!((slope - fd).abs() < 1e-4 * peak, "{kind} phi/h={s}: table slope {slope} vs {fd}");
    }

    #[test]
    fn density_map_is_zero_beyond_h(kind in density_kernels(), h in log_uniform(1e-4, 1e4), s in 1.0..10.0f64) {
        let k = AnyKernel::<f64, 3>::new(kind, h).unwrap();
        let map = DensityMap::<f64, 3>::new(&k, 1000.0, 64).unwrap();
        prop_assert_eq!(map.density(s * h), 0.0);
        prop_assert_eq!(map.volume_fraction_derivative(s * h), 0.0);
        prop_assert_eq!(map.density_gradient(s * h, &Vector3::new(0.0, 1.0, 0.0)), Vector3::zeros());
    }

    #[test]
    fn wall_pressure_pushes_into_the_fluid(kind in density_kernels(), s in 0.0..0.99f64, p in 1e-3..1e3f64, dir in unit_vector::<2>(), symmetric in any::<bool>()) {
        let h = 0.1;
        let k = AnyKernel::<f64, 2>::new(kind, h).unwrap();
        let map = DensityMap::<f64, 2>::new(&k, 1000.0, 256).unwrap();
        let n = Vector2::from(dir);
        let form = if symmetric { PressureForm::Symmetric } else { PressureForm::Seed };
        let a = map.pressure_acceleration(s * h, &n, p, 1000.0, form);
        prop_assert!(a.dot(&n) > 0.0 && (a - n * a.dot(&n)).norm() <= 1e-12 * a.norm());
        prop_assert_eq!(map.pressure_acceleration(s * h, &n, -p, 1000.0, form), Vector2::zeros(), "a wall never pulls");
    }

    #[test]
    fn penalty_acts_only_inside_its_radius_along_the_gradient(k in 1e-2..1e4f64, r in 1e-3..1.0f64, phi in -2.0..2.0f64, dir in unit_vector::<3>()) {
        let pen = Penalty::new(k, r).unwrap();
        let n = Vector3::from(dir);
        let a = pen.acceleration(phi, &n);
        if phi >= r {
            prop_assert_eq!(a, Vector3::zeros());
        } else {
            prop_assert!((a - n * (k * (r - phi))).norm() <= 1e-12 * a.norm());
            prop_assert!(a.dot(&n) > 0.0, "the penalty pushes into the fluid");
        }
        prop_assert_eq!(pen.force(phi, &n, 7.0), a * 7.0);
    }

    #[test]
    fn guard_restores_margin_and_removes_inward_velocity(spec in tree::<2>(), p in point::<2>(3.0), v in point::<2>(5.0), margin in 0.0..0.05f64) {
        let sdf = spec.build::<f64, 2>().unwrap();
        let guard = NonPenetrationGuard::new(margin).unwrap();
        let (mut x, mut vel) = (SVector::<f64, 2>::from(p), SVector::<f64, 2>::from(v));
        let phi0 = sdf.distance(&x);
        let acted = guard.apply(&sdf, &mut x, &mut vel);
        prop_assert_eq!(acted, phi0 < margin);
        if acted {
            // Exact SDFs land on the margin in one projection; CSG seams can
            // need several and are bounded by the projection count, so the
            // assertion is for exact trees only.
            if sdf.is_exact() {
                prop_assert!(sdf.distance(&x) >= margin - 1e-9, "phi after guard {}", sdf.distance(&x));
                prop_assert!(vel.dot(&sdf.gradient(&x)) >= -1e-9);
            }
        } else {
            prop_assert_eq!((x, vel), (SVector::<f64, 2>::from(p), SVector::<f64, 2>::from(v)));
        }
    }
}

#[test]
fn walls_at_a_planar_floor_give_the_tabulated_density() {
    let mut scene =
        Scene::from_toml_str(include_str!("../../sph-core/tests/data/minimal_2d.toml")).unwrap();
    // The continuum map (the layered one: tests/layered_walls.rs).
    scene.boundary.model = BoundaryModel::DensityMap {
        resolution: 1024,
        layers: WallLayers::Continuum,
    };
    let walls = Walls::<f64, 2>::from_scene(&scene).unwrap();
    let k = AnyKernel::<f64, 2>::new(
        scene.physics.kernels.density,
        scene.physics.smoothing_length,
    )
    .unwrap();
    // The floor of the inside-box tank is y = 0; at x = 1 no side wall is within h.
    let s = walls.sample(&Vector2::new(1.0, 0.05)).unwrap();
    assert!((s.phi - 0.05).abs() < 1e-12 && s.grad == Vector2::new(0.0, 1.0));
    let want = scene.physics.rest_density * brute_force_2d(&k, 0.05);
    assert!((walls.density(&s) - want).abs() < 1e-5 * scene.physics.rest_density);
    let floor = HalfSpace::new(Vector2::new(0.0, 1.0), Vector2::zeros()).unwrap();
    assert!((floor.distance(&Vector2::new(1.0, 0.05)) - s.phi).abs() < 1e-12);
}

/// Brute force in 2D: `weight(x, y)` integrated over the part of the
/// support with `y < y_hi` and `x < x_hi` (Cartesian Gauss-Legendre whose
/// limits follow the region's edges, so the integrand is smooth).
fn brute_force_quadrant_2d(h: f64, y_hi: f64, x_hi: f64, weight: impl Fn(f64, f64) -> f64) -> f64 {
    let top = y_hi.min(h);
    if top <= -h {
        return 0.0;
    }
    integrate(
        |y| {
            let x_max = (h * h - y * y).max(0.0).sqrt();
            let right = x_hi.min(x_max);
            if right <= -x_max {
                0.0
            } else {
                integrate(|x| weight(x, y), -x_max, right, 48)
            }
        },
        -h,
        top,
        48,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// In a box corner the walls' share (product of the faces' fluid
    /// shares) is within 2e-3 of the quadrature over the L-shaped solid,
    /// where the nearest wall alone is off by up to 1/4.
    #[test]
    fn corner_share_matches_quadrature(a in 0.0..1.0f64, b in 0.0..1.0f64) {
        let h = 0.1;
        let k = AnyKernel::<f64, 2>::new(KernelKind::WendlandC2, h).unwrap();
        let map = DensityMap::<f64, 2>::new(&k, 1000.0, 1024).unwrap();
        // A tank [0, 1]^2; the particle at (a h, b h) from the corner.
        let tank = sph_core::geometry::SdfSpec::InsideBox {
            center: vec![0.5, 0.5],
            half_extents: vec![0.5, 0.5],
        }
        .build::<f64, 2>()
        .unwrap();
        let x = Vector2::new(a * h, b * h);
        let terms = sph_boundaries::wall_terms(
            &map,
            &tank,
            &x,
            tank.distance_and_gradient(&x),
            &Vector2::zeros(),
        );
        // Solid relative to the particle: x' < -a h or y' < -b h, by
        // inclusion-exclusion of the two half-planes and their quadrant.
        let w = |px: f64, py: f64| k.w((px * px + py * py).sqrt());
        let exact = brute_force_2d(&k, a * h) + brute_force_2d(&k, b * h)
            - brute_force_quadrant_2d(h, -b * h, -a * h, w);
        prop_assert!((terms.share - exact).abs() < 2e-3, "share {} vs {exact}", terms.share);
    }

    /// The hydrostatic moments equal their defining integrals over the solid
    /// half-space (r = particle - solid point; here the solid is y' < -phi):
    /// `A_n = int r_n^2 W'/|r|`, `A_t = int r_t^2 W'/|r|`.
    #[test]
    fn hydrostatic_moments_match_quadrature(kind in density_kernels(), s in -1.0..1.0f64) {
        let h = 0.1;
        let k = AnyKernel::<f64, 2>::new(kind, h).unwrap();
        let map = DensityMap::<f64, 2>::new(&k, 1000.0, 1024).unwrap();
        let phi = s * h;
        let (an, at) = map.hydrostatic_moments(phi);
        let dw = |px: f64, py: f64| {
            let r = (px * px + py * py).sqrt();
            if r > 0.0 { k.dw_dr(r) / r } else { 0.0 }
        };
        let en = brute_force_quadrant_2d(h, -phi, h, |px, py| py * py * dw(px, py));
        let et = brute_force_quadrant_2d(h, -phi, h, |px, py| px * px * dw(px, py));
        prop_assert!((an - en).abs() < 1e-4 && (at - et).abs() < 1e-4, "{kind:?} s {s}: ({an}, {at}) vs ({en}, {et})");
    }
}

#[test]
fn hydrostatic_moments_are_minus_one_half_on_the_wall_and_minus_one_inside() {
    for kind in [KernelKind::WendlandC2, KernelKind::CubicSpline] {
        let k2 = AnyKernel::<f64, 2>::new(kind, 0.1).unwrap();
        let k3 = AnyKernel::<f64, 3>::new(kind, 0.1).unwrap();
        let m2 = DensityMap::<f64, 2>::new(&k2, 1000.0, 512).unwrap();
        let m3 = DensityMap::<f64, 3>::new(&k3, 1000.0, 512).unwrap();
        for (an, at) in [m2.hydrostatic_moments(0.0), m3.hydrostatic_moments(0.0)] {
            assert!(
                (an + 0.5).abs() < 1e-6 && (at + 0.5).abs() < 1e-6,
                "{an} {at}"
            );
        }
        assert_eq!(m3.hydrostatic_moments(-0.1), (-1.0, -1.0));
        assert_eq!(m3.hydrostatic_moments(0.1), (0.0, 0.0));
    }
}
