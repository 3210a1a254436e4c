//! A half-space bounded by a plane (a line in 2D).

use super::Sdf;
use crate::{ParameterError, Real};
use nalgebra::SVector;

/// The half-space `{x : n . (x - p0) > 0}` of fluid, bounded by the plane
/// through `p0` with unit normal `n` pointing into the fluid. A floor at
/// `y = 0` is `HalfSpace::new(e_y, 0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfSpace<T: Real, const D: usize> {
    normal: SVector<T, D>,
    point: SVector<T, D>,
}

impl<T: Real, const D: usize> HalfSpace<T, D> {
    /// The half-space on the side `normal` points to; `normal` is
    /// normalised here and must not be zero.
    pub fn new(normal: SVector<T, D>, point: SVector<T, D>) -> Result<Self, ParameterError> {
        crate::constants::assert_dimension::<D>();
        let n = normal.norm();
        if !(n.finite() && n > T::zero()) {
            return Err(ParameterError::new(
                "normal",
                "must be a finite non-zero vector, |n|",
                n.as_f64(),
            ));
        }
        Ok(Self {
            normal: normal / n,
            point,
        })
    }
}

impl<T: Real, const D: usize> Sdf<T, D> for HalfSpace<T, D> {
    #[inline]
    fn distance(&self, p: &SVector<T, D>) -> T {
        self.normal.dot(&(p - self.point))
    }
    #[inline]
    fn gradient(&self, _p: &SVector<T, D>) -> SVector<T, D> {
        self.normal
    }
    fn is_exact(&self) -> bool {
        true
    }
}
