//! A solid capsule.

use super::{Sdf, axis, unit_or};
use crate::{ParameterError, Real};
use nalgebra::SVector;

/// A solid capsule: all points within `radius` of the segment from `a` to
/// `b` (a stadium in 2D); fluid is outside. Exact on both sides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule<T: Real, const D: usize> {
    a: SVector<T, D>,
    ba: SVector<T, D>,
    inv_len2: T,
    radius: T,
}

impl<T: Real, const D: usize> Capsule<T, D> {
    /// A capsule; `radius` must be finite and > 0 (a = b gives a ball).
    pub fn new(a: SVector<T, D>, b: SVector<T, D>, radius: T) -> Result<Self, ParameterError> {
        crate::constants::assert_dimension::<D>();
        let r = radius.as_f64();
        if !(r.is_finite() && r > 0.0) {
            return Err(ParameterError::new("radius", "must be finite and > 0", r));
        }
        let ba = b - a;
        let len2 = ba.norm_squared();
        let inv_len2 = if len2 > T::zero() {
            T::one() / len2
        } else {
            T::zero()
        };
        Ok(Self {
            a,
            ba,
            inv_len2,
            radius,
        })
    }

    #[inline]
    fn offset(&self, p: &SVector<T, D>) -> SVector<T, D> {
        let pa = p - self.a;
        let t = (pa.dot(&self.ba) * self.inv_len2).clamp(T::zero(), T::one());
        pa - self.ba * t
    }

    /// A unit vector normal to the axis, for points on the axis itself.
    fn normal_to_axis(&self) -> SVector<T, D> {
        let k = self.ba.iamin();
        let e = axis::<T, D>(k);
        let t = e.dot(&self.ba) * self.inv_len2;
        unit_or(e - self.ba * t, e)
    }
}

impl<T: Real, const D: usize> Sdf<T, D> for Capsule<T, D> {
    #[inline]
    fn distance(&self, p: &SVector<T, D>) -> T {
        self.offset(p).norm() - self.radius
    }
    #[inline]
    fn gradient(&self, p: &SVector<T, D>) -> SVector<T, D> {
        let v = self.offset(p);
        if v.norm_squared() > T::zero() {
            v.normalize()
        } else {
            self.normal_to_axis()
        }
    }
    fn is_exact(&self) -> bool {
        true
    }
}
