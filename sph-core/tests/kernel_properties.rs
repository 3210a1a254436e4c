//! Contract: every kernel, in 2D and 3D, for any support h in [1e-4, 1e4]:
//! W integrates to 1 over its support (within 1e-4), W >= 0, W = 0 for
//! r >= h, grad W is odd (grad W(-r) = -grad W(r)), grad W equals a central
//! finite difference of W, the Laplacian equals the finite-difference
//! Laplacian where it is defined, and every value at r = 0 and r = h is
//! finite, in f32 and f64. A wrong normalisation constant fails the first
//! property: the seed's 3D spiky constant `15/(pi h^6)` in 2D integrates to
//! `1.5/h`.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::support;

use nalgebra::SVector;
use proptest::prelude::*;
use sph_core::Real;
use sph_core::constants::unit_sphere_measure;
use sph_core::kernels::{AnyKernel, AnyLaplacianKernel, Kernel, KernelKind, KernelLaplacian};
use support::{integrate, log_uniform, unit_vector};

/// The integral of a radial function W(r) over the ball of radius h in D
/// dimensions: `S_D int_0^h W(r) r^(D-1) dr`, on 64 pieces (the cubic
/// spline's kink at h/2 is a piece boundary).
fn radial_integral<const D: usize>(w: impl Fn(f64) -> f64, h: f64) -> f64 {
    unit_sphere_measure::<D>() * integrate(|r| w(r) * r.powi(D as i32 - 1), 0.0, h, 64)
}

fn kinds() -> impl Strategy<Value = KernelKind> {
    prop::sample::select(KernelKind::ALL.to_vec())
}

fn laplacian_kinds() -> impl Strategy<Value = KernelKind> {
    prop::sample::select(
        KernelKind::ALL
            .iter()
            .copied()
            .filter(|k| k.has_laplacian())
            .collect::<Vec<_>>(),
    )
}

fn vector<const D: usize>(dir: [f64; D], len: f64) -> SVector<f64, D> {
    SVector::from_fn(|k, _| dir[k] * len)
}

fn check_normalised<const D: usize>(kind: KernelKind, h: f64) -> Result<(), TestCaseError> {
    let k64 = AnyKernel::<f64, D>::new(kind, h).unwrap();
    let k32 = AnyKernel::<f32, D>::new(kind, h as f32).unwrap();
    let i64 = radial_integral::<D>(|r| k64.w(r), h);
    let h32 = f64::from(k32.support());
    let i32 = radial_integral::<D>(|r| f64::from(k32.w(r as f32)), h32);
    prop_assert!(
        (i64 - 1.0).abs() < 1e-4,
        "{kind} {D}D h={h}: f64 integral {i64}"
    );
    prop_assert!(
        (i32 - 1.0).abs() < 1e-4,
        "{kind} {D}D h={h}: f32 integral {i32}"
    );
    Ok(())
}

fn check_support<const D: usize>(kind: KernelKind, h: f64, q: f64) -> Result<(), TestCaseError> {
    let k = AnyKernel::<f64, D>::new(kind, h).unwrap();
    let r = q * h;
    let w = k.w(r);
    prop_assert!(w >= 0.0, "{kind} {D}D: W({r}) = {w} < 0 with h = {h}");
    if q >= 1.0 {
        prop_assert_eq!(w, 0.0);
        prop_assert_eq!(k.dw_dr(r), 0.0);
    }
    Ok(())
}

fn check_gradient<const D: usize>(
    kind: KernelKind,
    h: f64,
    dir: [f64; D],
    q: f64,
) -> Result<(), TestCaseError> {
    let k = AnyKernel::<f64, D>::new(kind, h).unwrap();
    let x = vector(dir, q * h);
    let g = k.grad_w(&x);
    prop_assert_eq!(k.grad_w(&-x), -g, "grad W must be odd");
    // Central difference with step 1e-5 h: truncation ~ (1e-5/q)^2 and
    // round-off ~ 1e-16/1e-5 are both far below the 1e-4 tolerance for q >= 0.05.
    let d = 1e-5 * h;
    let fd = SVector::<f64, D>::from_fn(|a, _| {
        let mut e = SVector::<f64, D>::zeros();
        e[a] = d;
        (k.w((x + e).norm()) - k.w((x - e).norm())) / (2.0 * d)
    });
    prop_assert!(
        (fd - g).norm() <= 1e-4 * g.norm(),
        "{kind} {D}D h={h} q={q}: grad {g:?} vs finite difference {fd:?}"
    );
    Ok(())
}

fn check_laplacian<const D: usize>(
    kind: KernelKind,
    h: f64,
    dir: [f64; D],
    q: f64,
) -> Result<(), TestCaseError> {
    let k = AnyLaplacianKernel::<f64, D>::new(kind, h).unwrap();
    let x = vector(dir, q * h);
    let lap = k.laplacian_w(q * h);
    // Step 1e-5 h: truncation ~ 1e-10 f'''' and round-off ~ 1e-16 W / 1e-10
    // stay below 1e-4 of the Laplacian's peak |lap W(0)|, the scale the
    // tolerance is taken against (the Laplacian changes sign on the support).
    let d = 1e-5 * h;
    let w0 = k.w(x.norm());
    let fd: f64 = (0..D)
        .map(|a| {
            let mut e = SVector::<f64, D>::zeros();
            e[a] = d;
            (k.w((x + e).norm()) - 2.0 * w0 + k.w((x - e).norm())) / (d * d)
        })
        .sum();
    let scale = k.laplacian_w(0.0).abs();
    prop_assert!(
        (fd - lap).abs() <= 1e-4 * scale,
        "{kind} {D}D h={h} q={q}: laplacian {lap} vs finite difference {fd}"
    );
    Ok(())
}

fn check_finite<T: Real, const D: usize>(kind: KernelKind, h: f64) -> Result<(), TestCaseError> {
    let k = AnyKernel::<T, D>::new(kind, T::of(h)).unwrap();
    let h = k.support();
    for r in [T::zero(), T::of(1e-30), h * T::of(0.5), h, h * T::of(2.0)] {
        let mut v = SVector::<T, D>::zeros();
        v[0] = r;
        let g = k.grad_w(&v);
        prop_assert!(
            k.w(r).finite() && k.dw_dr(r).finite(),
            "{kind} {D}D {}: W or dW/dr not finite at r = {r} (h = {h})",
            T::NAME
        );
        prop_assert!(
            g.iter().all(|c| c.finite()),
            "{kind} {D}D {}: grad not finite at r = {r}",
            T::NAME
        );
        if let Ok(l) = AnyLaplacianKernel::<T, D>::new(kind, h) {
            prop_assert!(
                l.laplacian_w(r).finite(),
                "{kind} {D}D {}: Laplacian not finite at r = {r}",
                T::NAME
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn kernels_integrate_to_one(kind in kinds(), h in log_uniform(1e-4, 1e4)) {
        check_normalised::<2>(kind, h)?;
        check_normalised::<3>(kind, h)?;
    }

    #[test]
    fn kernels_are_non_negative_with_compact_support(kind in kinds(), h in log_uniform(1e-4, 1e4), q in 0.0..3.0f64) {
        check_support::<2>(kind, h, q)?;
        check_support::<3>(kind, h, q)?;
        check_support::<2>(kind, h, 1.0)?;
        check_support::<3>(kind, h, 1.0)?;
    }

    #[test]
    fn gradient_is_odd_and_matches_finite_difference(
        kind in kinds(), h in log_uniform(1e-4, 1e4),
        d2 in unit_vector::<2>(), d3 in unit_vector::<3>(), q in 0.05..0.98f64,
    ) {
        check_gradient::<2>(kind, h, d2, q)?;
        check_gradient::<3>(kind, h, d3, q)?;
    }

    #[test]
    fn laplacian_matches_finite_difference(
        kind in laplacian_kinds(), h in log_uniform(1e-4, 1e4),
        d2 in unit_vector::<2>(), d3 in unit_vector::<3>(),
        q in (0.1..0.98f64).prop_filter("away from the cubic spline's kink", |q| (q - 0.5).abs() > 1e-3),
    ) {
        check_laplacian::<2>(kind, h, d2, q)?;
        check_laplacian::<3>(kind, h, d3, q)?;
    }

    #[test]
    fn values_are_finite_at_centre_and_support(kind in kinds(), h in log_uniform(1e-4, 1e4)) {
        check_finite::<f32, 2>(kind, h)?;
        check_finite::<f32, 3>(kind, h)?;
        check_finite::<f64, 2>(kind, h)?;
        check_finite::<f64, 3>(kind, h)?;
    }

    #[test]
    fn f32_agrees_with_f64(kind in kinds(), h in log_uniform(1e-4, 1e4), q in 0.01..1.0f64) {
        // f32 has 24 bits: a few ulps of rounding in sigma/h^D, q and the
        // shape polynomial give well under 1e-5 relative (cancellation in
        // 1 - q near the edge aside, hence the absolute floor at 1e-5 W(0)).
        let k64 = AnyKernel::<f64, 2>::new(kind, h).unwrap();
        let k32 = AnyKernel::<f32, 2>::new(kind, h as f32).unwrap();
        let r = q * h;
        let a = k64.w(r);
        let b = f64::from(k32.w(r as f32));
        prop_assert!((a - b).abs() <= 1e-5 * (a.abs() + k64.w(0.01 * h)), "{kind}: f64 {a} vs f32 {b}");
    }
}

/// The seed program's mistake, reproduced: the 3D spiky constant
/// `15/(pi h^6)` used in 2D integrates to 1.5/h (1.875 at the seed's h = 0.8), not 1. The same check the
/// property applies rejects it.
#[test]
fn seed_3d_spiky_constant_in_2d_is_not_normalised() {
    let h: f64 = 0.8;
    let seed_w = |r: f64| 15.0 / (std::f64::consts::PI * h.powi(6)) * (h - r).powi(3);
    let integral = radial_integral::<2>(seed_w, h);
    assert!((integral - 1.5 / h).abs() < 1e-9, "got {integral}");
    let ours = AnyKernel::<f64, 2>::new(KernelKind::Spiky, h).unwrap();
    assert!((radial_integral::<2>(|r| ours.w(r), h) - 1.0).abs() < 1e-12);
}

proptest! {
    #[test]
    fn grad_factor_is_dw_dr_over_r(kind in kinds(), h in log_uniform(1e-4, 1e4), q in 1e-3..1.2f64) {
        // Overrides cancel the division by r analytically; they must agree
        // with dW/dr / r to rounding (a few ulps of the larger term).
        let k = AnyKernel::<f64, 3>::new(kind, h).unwrap();
        let r = q * h;
        let (f, want) = (k.grad_factor(r), k.dw_dr(r) / r);
        prop_assert!((f - want).abs() <= 1e-12 * want.abs().max(k.grad_factor(0.5 * h).abs()), "{kind}: {f} vs {want}");
        let k2 = AnyKernel::<f64, 2>::new(kind, h).unwrap();
        let (f2, want2) = (k2.grad_factor(r), k2.dw_dr(r) / r);
        prop_assert!((f2 - want2).abs() <= 1e-12 * want2.abs().max(k2.grad_factor(0.5 * h).abs()), "{kind} 2D: {f2} vs {want2}");
    }
}
