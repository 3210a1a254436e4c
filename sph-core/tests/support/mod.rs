//! Shared strategies and numerical helpers for the sph-core property tests.
#![allow(dead_code)]

use proptest::prelude::*;
use sph_core::geometry::SdfSpec;

/// Log-uniform values in `[lo, hi]`: support radii from 1e-4 to 1e4 are all
/// equally likely per decade.
pub fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

/// Unit vectors in `D` dimensions (normalised Gaussian-like samples).
pub fn unit_vector<const D: usize>() -> impl Strategy<Value = [f64; D]> {
    proptest::array::uniform::<_, D>(-1.0..1.0f64)
        .prop_filter("not near zero", |v| {
            v.iter().map(|x| x * x).sum::<f64>() > 1e-4
        })
        .prop_map(|v| {
            let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            v.map(|x| x / n)
        })
}

/// Points in the box `[-s, s]^D`.
pub fn point<const D: usize>(s: f64) -> impl Strategy<Value = [f64; D]> {
    proptest::array::uniform::<_, D>(-s..s)
}

/// Gauss-Legendre nodes and weights on [-1, 1], by Newton iteration on the
/// Legendre polynomial (exact for polynomials of degree <= 2n - 1).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-15 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

/// Composite Gauss-Legendre integral of `f` over `[a, b]` in `pieces`
/// equal sub-intervals of 16 nodes each.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, pieces: usize) -> f64 {
    let (x, w) = gauss_legendre(16);
    let len = (b - a) / pieces as f64;
    let mut sum = 0.0;
    for p in 0..pieces {
        let lo = a + p as f64 * len;
        let mid = lo + 0.5 * len;
        for (xi, wi) in x.iter().zip(&w) {
            sum += wi * f(mid + 0.5 * len * xi);
        }
    }
    sum * 0.5 * len
}

/// Shapes with parameters in a box of side ~4 around the origin.
pub fn primitive<const D: usize>() -> impl Strategy<Value = SdfSpec> {
    let v = || point::<D>(1.5).prop_map(|p| p.to_vec());
    let pos = || proptest::array::uniform::<_, D>(0.2..1.5f64).prop_map(|p| p.to_vec());
    prop_oneof![
        (point::<D>(1.0), v()).prop_filter_map("non-zero normal", |(n, p)| {
            (n.iter().map(|x| x * x).sum::<f64>() > 1e-2).then(|| SdfSpec::HalfSpace {
                normal: n.to_vec(),
                point: p,
            })
        }),
        (v(), pos()).prop_map(|(center, half_extents)| SdfSpec::Box {
            center,
            half_extents
        }),
        (v(), 0.2..1.5f64).prop_map(|(center, radius)| SdfSpec::Sphere { center, radius }),
        (v(), v(), 0.1..1.0f64).prop_map(|(a, b, radius)| SdfSpec::Capsule { a, b, radius }),
        (v(), pos()).prop_map(|(center, half_extents)| SdfSpec::InsideBox {
            center,
            half_extents
        }),
        (v(), 0.2..1.5f64).prop_map(|(center, radius)| SdfSpec::InsideSphere { center, radius }),
        (v(), 0.2..1.5f64).prop_map(|(center, radius)| SdfSpec::Bowl { center, radius }),
    ]
}

pub fn tree<const D: usize>() -> impl Strategy<Value = SdfSpec> {
    primitive::<D>().prop_recursive(3, 8, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 1..3).prop_map(|of| SdfSpec::Union { of }),
            prop::collection::vec(inner.clone(), 1..3).prop_map(|of| SdfSpec::Intersection { of }),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| SdfSpec::Difference {
                from: Box::new(a),
                subtract: Box::new(b)
            }),
            (point::<D>(1.0), inner).prop_map(|(o, s)| SdfSpec::Translate {
                offset: o.to_vec(),
                shape: Box::new(s)
            }),
        ]
    })
}
