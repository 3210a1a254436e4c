//! Contract: for every SDF primitive and CSG combination, in 2D and 3D, the
//! sign of `distance` equals membership of the fluid's domain computed
//! independently from the shape's definition (positive inside the fluid);
//! for the exact primitives `|gradient| = 1` and stepping `-phi * gradient`
//! lands on the wall; `gradient` equals a central finite difference wherever
//! the field is differentiable; union, intersection and difference have the
//! membership of the set operation. A flipped sign convention, a box gradient
//! on the wrong axis or `max` for intersection fails these.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::support;

use nalgebra::SVector;
use proptest::prelude::*;
use sph_core::geometry::{Sdf, SdfSpec};
use support::{point, primitive, tree};

fn sv<const D: usize>(v: &[f64]) -> SVector<f64, D> {
    SVector::from_fn(|k, _| v[k])
}

/// Independent membership of the fluid's domain, from each shape's
/// definition, with `margin` of doubt: `None` when x is within `margin` of
/// the wall in a way the definition cannot decide cleanly.
fn member<const D: usize>(s: &SdfSpec, x: &SVector<f64, D>) -> bool {
    match s {
        SdfSpec::HalfSpace { normal, point } => sv::<D>(normal).dot(&(x - sv::<D>(point))) > 0.0,
        SdfSpec::Box {
            center,
            half_extents,
        } => !(0..D).all(|k| (x[k] - center[k]).abs() <= half_extents[k]),
        SdfSpec::Sphere { center, radius } => (x - sv::<D>(center)).norm() > *radius,
        SdfSpec::Capsule { a, b, radius } => {
            let (a, b) = (sv::<D>(a), sv::<D>(b));
            // Brute force over 20001 points of the axis.
            let d = (0..=20000)
                .map(|i| (x - (a + (b - a) * (i as f64 / 20000.0))).norm())
                .fold(f64::INFINITY, f64::min);
            d > *radius
        }
        SdfSpec::InsideBox {
            center,
            half_extents,
        } => (0..D).all(|k| (x[k] - center[k]).abs() < half_extents[k]),
        SdfSpec::InsideSphere { center, radius } => (x - sv::<D>(center)).norm() < *radius,
        SdfSpec::Bowl { center, radius } => {
            (x - sv::<D>(center)).norm() < *radius || x[1] > center[1]
        }
        SdfSpec::Union { of } => of.iter().any(|s| member(s, x)),
        SdfSpec::Intersection { of } => of.iter().all(|s| member(s, x)),
        SdfSpec::Difference { from, subtract } => member(from, x) && !member(subtract, x),
        SdfSpec::Translate { offset, shape } => member(shape, &(x - sv::<D>(offset))),
    }
}

fn check_sign<const D: usize>(spec: &SdfSpec, p: [f64; D]) -> Result<(), TestCaseError> {
    let sdf = spec.build::<f64, D>().unwrap();
    let x = SVector::<f64, D>::from(p);
    let phi = sdf.distance(&x);
    // Within 1e-3 of a wall the brute-force capsule axis (spacing ~1e-4)
    // could decide wrongly; elsewhere membership is unambiguous.
    prop_assume!(phi.abs() > 1e-3);
    prop_assert_eq!(
        phi > 0.0,
        member(spec, &x),
        "{:?} at {:?}: phi = {}",
        spec,
        p,
        phi
    );
    let f32_sdf = spec.build::<f32, D>().unwrap();
    let phi32 = f32_sdf.distance(&x.map(|c| c as f32));
    prop_assert!(
        phi32.is_finite() && (f64::from(phi32) - phi).abs() < 1e-5,
        "f32 {phi32} vs f64 {phi}"
    );
    Ok(())
}

fn check_exact<const D: usize>(spec: &SdfSpec, p: [f64; D]) -> Result<(), TestCaseError> {
    let sdf = spec.build::<f64, D>().unwrap();
    prop_assert!(sdf.is_exact());
    let x = SVector::<f64, D>::from(p);
    let (phi, g) = sdf.distance_and_gradient(&x);
    prop_assert!(
        (g.norm() - 1.0).abs() < 1e-12,
        "{spec:?} at {p:?}: |grad| = {}",
        g.norm()
    );
    // Closest-point projection of an exact SDF lands on the wall.
    let on_wall = x - g * phi;
    let phi_wall = sdf.distance(&on_wall);
    prop_assert!(
        phi_wall.abs() < 1e-9 * (1.0 + phi.abs()),
        "{spec:?}: projection of {p:?} has phi {phi_wall}"
    );
    Ok(())
}

fn check_gradient<const D: usize>(spec: &SdfSpec, p: [f64; D]) -> Result<(), TestCaseError> {
    let sdf = spec.build::<f64, D>().unwrap();
    let x = SVector::<f64, D>::from(p);
    let g = sdf.gradient(&x);
    let d = 1e-6;
    let mut fd = SVector::<f64, D>::zeros();
    for a in 0..D {
        let mut e = SVector::<f64, D>::zeros();
        e[a] = d;
        let (fwd, bwd) = (
            sdf.distance(&(x + e)) - sdf.distance(&x),
            sdf.distance(&x) - sdf.distance(&(x - e)),
        );
        // A kink (medial axis, CSG seam) between x - e and x + e shows as
        // one-sided slopes that differ; there the gradient is one-sided by
        // definition and no finite difference applies.
        prop_assume!((fwd - bwd).abs() < 1e-3 * d);
        fd[a] = (fwd + bwd) / (2.0 * d);
    }
    // Central differences of a piecewise-smooth field: truncation ~ d^2/R^2,
    // round-off ~ 1e-16/1e-6; 1e-6 is far above both.
    prop_assert!(
        (fd - g).norm() < 1e-6,
        "{spec:?} at {p:?}: gradient {g:?} vs finite difference {fd:?}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn sign_is_membership_2d(spec in tree::<2>(), p in point::<2>(3.0)) { check_sign::<2>(&spec, p)?; }

    #[test]
    fn sign_is_membership_3d(spec in tree::<3>(), p in point::<3>(3.0)) { check_sign::<3>(&spec, p)?; }

    #[test]
    fn exact_primitives_have_unit_gradient_and_project_onto_the_wall_2d(spec in primitive::<2>(), p in point::<2>(3.0)) {
        check_exact::<2>(&spec, p)?;
    }

    #[test]
    fn exact_primitives_have_unit_gradient_and_project_onto_the_wall_3d(spec in primitive::<3>(), p in point::<3>(3.0)) {
        check_exact::<3>(&spec, p)?;
    }

    #[test]
    fn gradient_is_the_finite_difference_2d(spec in tree::<2>(), p in point::<2>(3.0)) { check_gradient::<2>(&spec, p)?; }

    #[test]
    fn gradient_is_the_finite_difference_3d(spec in tree::<3>(), p in point::<3>(3.0)) { check_gradient::<3>(&spec, p)?; }
}

#[test]
fn seed_container_is_positive_inside() {
    // The seed-1 container: c = (1.65, 1.65), R = 0.71 * 3.5.
    let spec = SdfSpec::InsideSphere {
        center: vec![1.65, 1.65],
        radius: 0.71 * 3.5,
    };
    let sdf = spec.build::<f64, 2>().unwrap();
    let c = SVector::<f64, 2>::new(1.65, 1.65);
    assert!((sdf.distance(&c) - 2.485).abs() < 1e-12);
    let wall_side = SVector::<f64, 2>::new(1.65 + 2.0, 1.65);
    assert_eq!(
        sdf.gradient(&wall_side),
        SVector::<f64, 2>::new(-1.0, 0.0),
        "gradient points into the fluid"
    );
}
