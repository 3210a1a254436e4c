//! A half-sphere bowl.

use super::{Sdf, axis, unit_or};
use crate::{ParameterError, Real};
use nalgebra::SVector;

/// A bowl: a hemispherical hollow of radius `radius` centred at `center`,
/// cut into a solid that fills everything below the plane `y = center.y`.
/// The fluid's domain is the inside of the sphere together with the whole
/// half-space above the rim plane (y is axis 1, "up", in 2D and 3D); fluid
/// that splashes over the rim lands on the flat top face.
///
/// The distance is exact on both sides: below the rim the nearest wall is the
/// sphere, above it the rim circle or the top face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bowl<T: Real, const D: usize> {
    center: SVector<T, D>,
    radius: T,
}

impl<T: Real, const D: usize> Bowl<T, D> {
    /// A bowl; `radius` must be finite and > 0.
    pub fn new(center: SVector<T, D>, radius: T) -> Result<Self, ParameterError> {
        crate::constants::assert_dimension::<D>();
        let r = radius.as_f64();
        if !(r.is_finite() && r > 0.0) {
            return Err(ParameterError::new("radius", "must be finite and > 0", r));
        }
        Ok(Self { center, radius })
    }

    #[inline]
    fn eval(&self, p: &SVector<T, D>) -> (T, SVector<T, D>) {
        let rel = p - self.center;
        let y = rel[1];
        let up = axis::<T, D>(1);
        let mut horizontal = rel;
        horizontal[1] = T::zero();
        let rho = horizontal.norm();
        if y >= T::zero() {
            if rho >= self.radius {
                (y, up)
            } else {
                // Nearest wall point: the rim circle at height 0, radius R.
                let dr = self.radius - rho;
                let out = unit_or(horizontal, axis(0));
                let v = up * y - out * dr;
                let d = v.norm();
                (d, unit_or(v, up))
            }
        } else {
            let dist = rel.norm();
            if dist <= self.radius {
                (self.radius - dist, -unit_or(rel, -up))
            } else {
                // Inside the solid: nearer of the hollow and the top face.
                let to_sphere = dist - self.radius;
                let to_top = -y;
                if to_sphere <= to_top {
                    (-to_sphere, -rel / dist)
                } else {
                    (y, up)
                }
            }
        }
    }
}

impl<T: Real, const D: usize> Sdf<T, D> for Bowl<T, D> {
    #[inline]
    fn distance(&self, p: &SVector<T, D>) -> T {
        self.eval(p).0
    }
    #[inline]
    fn gradient(&self, p: &SVector<T, D>) -> SVector<T, D> {
        self.eval(p).1
    }
    #[inline]
    fn distance_and_gradient(&self, p: &SVector<T, D>) -> (T, SVector<T, D>) {
        self.eval(p)
    }
    fn is_exact(&self) -> bool {
        true
    }
}
