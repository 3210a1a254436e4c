//! Containers: the inside of a box, the inside of a sphere.

use super::{Sdf, SolidBox, Sphere, axis, unit_or};
use crate::{ParameterError, Real};
use nalgebra::SVector;

/// The inside of an axis-aligned box: a closed tank. `phi` is the distance to
/// the nearest face inside, negative outside. Exact on both sides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InsideBox<T: Real, const D: usize> {
    shape: SolidBox<T, D>,
}

impl<T: Real, const D: usize> InsideBox<T, D> {
    /// A tank with centre `center` and half-extents `half` (each > 0).
    pub fn new(center: SVector<T, D>, half: SVector<T, D>) -> Result<Self, ParameterError> {
        Ok(Self {
            shape: SolidBox::new(center, half)?,
        })
    }

    /// The tank's centre.
    pub fn center(&self) -> &SVector<T, D> {
        &self.shape.center
    }

    /// The tank's half-extents.
    pub fn half_extents(&self) -> &SVector<T, D> {
        &self.shape.half
    }
}

impl<T: Real, const D: usize> Sdf<T, D> for InsideBox<T, D> {
    #[inline]
    fn distance(&self, p: &SVector<T, D>) -> T {
        -self.shape.solid(p).0
    }
    #[inline]
    fn gradient(&self, p: &SVector<T, D>) -> SVector<T, D> {
        -self.shape.solid(p).1
    }
    #[inline]
    fn distance_and_gradient(&self, p: &SVector<T, D>) -> (T, SVector<T, D>) {
        let (d, g) = self.shape.solid(p);
        (-d, -g)
    }
    fn is_exact(&self) -> bool {
        true
    }
}

/// The inside of a sphere (circle in 2D): `phi = R - |x - c|`, the seed's
/// container.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InsideSphere<T: Real, const D: usize> {
    ball: Sphere<T, D>,
}

impl<T: Real, const D: usize> InsideSphere<T, D> {
    /// A spherical tank; `radius` must be finite and > 0.
    pub fn new(center: SVector<T, D>, radius: T) -> Result<Self, ParameterError> {
        Ok(Self {
            ball: Sphere::new(center, radius)?,
        })
    }
}

impl<T: Real, const D: usize> Sdf<T, D> for InsideSphere<T, D> {
    #[inline]
    fn distance(&self, p: &SVector<T, D>) -> T {
        self.ball.radius - (p - self.ball.center).norm()
    }
    #[inline]
    fn gradient(&self, p: &SVector<T, D>) -> SVector<T, D> {
        // At the centre every direction is as near the wall; pick +x.
        -unit_or(p - self.ball.center, -axis::<T, D>(0))
    }
    fn is_exact(&self) -> bool {
        true
    }
}
