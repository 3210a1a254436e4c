//! The signed-distance trait.

use crate::Real;
use nalgebra::SVector;
use std::fmt::Debug;

/// A signed distance field, positive inside the fluid's domain.
///
/// `gradient` is analytic (never a finite difference) and a unit vector
/// wherever the field is differentiable; on a medial axis (the centre of a
/// sphere, the diagonal of a box) it returns one of the one-sided gradients,
/// never NaN.
///
/// # Example
/// ```
/// use sph_core::geometry::{InsideSphere, Sdf};
/// use nalgebra::Vector2;
/// let tank = InsideSphere::new(Vector2::new(0.0, 0.0), 1.0).unwrap();
/// assert_eq!(tank.distance(&Vector2::new(0.25, 0.0)), 0.75); // inside: fluid
/// assert!(tank.distance(&Vector2::new(2.0, 0.0)) < 0.0); // outside: solid
/// assert_eq!(tank.gradient(&Vector2::new(0.5, 0.0)), Vector2::new(-1.0, 0.0));
/// ```
pub trait Sdf<T: Real, const D: usize>: Debug + Send + Sync {
    /// Signed distance at `p`.
    fn distance(&self, p: &SVector<T, D>) -> T;

    /// Gradient of the distance at `p`, pointing into the fluid.
    fn gradient(&self, p: &SVector<T, D>) -> SVector<T, D>;

    /// Both at once (shapes override this where they share work).
    #[inline]
    fn distance_and_gradient(&self, p: &SVector<T, D>) -> (T, SVector<T, D>) {
        (self.distance(p), self.gradient(p))
    }

    /// Whether `distance` is the exact Euclidean distance to the wall on
    /// both sides (so `|gradient| = 1` almost everywhere). CSG combinations
    /// are only bounds on one side and say `false`.
    fn is_exact(&self) -> bool;
}
