//! Constructive solid geometry on fluid domains.
//!
//! The operations act on the fluid's domain (where phi > 0): the union of two
//! domains is `max(phi_a, phi_b)`, the intersection `min`, the difference
//! `A \ B` is `min(phi_a, -phi_b)`. The gradient is that of the branch chosen.
//! The results are exact distances only on one side; the sign, which decides
//! membership, is always exact.

use crate::Real;
use nalgebra::SVector;

/// A distance and its gradient at one point.
pub type Eval<T, const D: usize> = (T, SVector<T, D>);

/// Union of fluid domains: the larger distance and its gradient.
#[inline]
#[must_use]
pub fn union<T: Real, const D: usize>(a: Eval<T, D>, b: Eval<T, D>) -> Eval<T, D> {
    if b.0 > a.0 { b } else { a }
}

/// Intersection of fluid domains: the smaller distance and its gradient.
#[inline]
#[must_use]
pub fn intersection<T: Real, const D: usize>(a: Eval<T, D>, b: Eval<T, D>) -> Eval<T, D> {
    if b.0 < a.0 { b } else { a }
}

/// The domain of `a` less the domain of `b`.
#[inline]
#[must_use]
pub fn difference<T: Real, const D: usize>(a: Eval<T, D>, b: Eval<T, D>) -> Eval<T, D> {
    intersection(a, (-b.0, -b.1))
}
