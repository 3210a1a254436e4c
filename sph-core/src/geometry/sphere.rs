//! A solid ball (disc in 2D).

use super::{Sdf, axis, unit_or};
use crate::{ParameterError, Real};
use nalgebra::SVector;

/// A solid ball of radius `radius` at `center`; fluid is outside it:
/// `phi = |x - c| - R`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere<T: Real, const D: usize> {
    pub(crate) center: SVector<T, D>,
    pub(crate) radius: T,
}

impl<T: Real, const D: usize> Sphere<T, D> {
    /// A ball; `radius` must be finite and > 0.
    pub fn new(center: SVector<T, D>, radius: T) -> Result<Self, ParameterError> {
        crate::constants::assert_dimension::<D>();
        let r = radius.as_f64();
        if !(r.is_finite() && r > 0.0) {
            return Err(ParameterError::new("radius", "must be finite and > 0", r));
        }
        Ok(Self { center, radius })
    }
}

impl<T: Real, const D: usize> Sdf<T, D> for Sphere<T, D> {
    #[inline]
    fn distance(&self, p: &SVector<T, D>) -> T {
        (p - self.center).norm() - self.radius
    }
    #[inline]
    fn gradient(&self, p: &SVector<T, D>) -> SVector<T, D> {
        unit_or(p - self.center, axis(0))
    }
    fn is_exact(&self) -> bool {
        true
    }
}
