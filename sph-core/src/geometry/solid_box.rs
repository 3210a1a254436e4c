//! A solid axis-aligned box.

use super::Sdf;
use crate::{ParameterError, Real};
use nalgebra::SVector;

/// A solid axis-aligned box (rectangle in 2D) with centre `center` and
/// half-extents `half`; fluid is outside it. Exact distance on both sides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidBox<T: Real, const D: usize> {
    pub(crate) center: SVector<T, D>,
    pub(crate) half: SVector<T, D>,
}

impl<T: Real, const D: usize> SolidBox<T, D> {
    /// A box; every half-extent must be finite and > 0.
    pub fn new(center: SVector<T, D>, half: SVector<T, D>) -> Result<Self, ParameterError> {
        crate::constants::assert_dimension::<D>();
        for (k, h) in half.iter().enumerate() {
            let h = h.as_f64();
            if !(h.is_finite() && h > 0.0) {
                return Err(ParameterError::new(
                    &format!("half_extents[{k}]"),
                    "must be finite and > 0",
                    h,
                ));
            }
        }
        Ok(Self { center, half })
    }

    /// Signed distance and gradient of the solid box (positive outside).
    #[inline]
    pub(crate) fn solid(&self, p: &SVector<T, D>) -> (T, SVector<T, D>) {
        let rel = p - self.center;
        let q = rel.abs() - self.half;
        let sign = |k: usize| {
            if rel[k] < T::zero() {
                -T::one()
            } else {
                T::one()
            }
        };
        let outside = q.map(|v| v.max(T::zero()));
        let d_out = outside.norm();
        if d_out > T::zero() {
            let mut g = outside / d_out;
            for k in 0..D {
                g[k] *= sign(k);
            }
            (d_out, g)
        } else {
            let k = q.imax();
            (q[k], super::axis::<T, D>(k) * sign(k))
        }
    }
}

impl<T: Real, const D: usize> Sdf<T, D> for SolidBox<T, D> {
    #[inline]
    fn distance(&self, p: &SVector<T, D>) -> T {
        self.solid(p).0
    }
    #[inline]
    fn gradient(&self, p: &SVector<T, D>) -> SVector<T, D> {
        self.solid(p).1
    }
    #[inline]
    fn distance_and_gradient(&self, p: &SVector<T, D>) -> (T, SVector<T, D>) {
        self.solid(p)
    }
    fn is_exact(&self) -> bool {
        true
    }
}
