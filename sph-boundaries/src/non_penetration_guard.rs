//! The last-resort non-penetration guard.

use nalgebra::SVector;
use sph_core::geometry::Sdf;
use sph_core::{ParameterError, Real};

/// A last resort, applied after integration: a particle closer than `margin`
/// to the wall (or inside it) is moved back along the gradient to
/// `phi = margin`, and the component of its velocity into the wall is
/// removed. A good boundary model rarely triggers it; backends count how
/// often it acts (`StepStats::guard_activations`).
///
/// # Example
/// ```
/// use sph_boundaries::NonPenetrationGuard;
/// use sph_core::geometry::HalfSpace;
/// use nalgebra::Vector2;
/// let floor = HalfSpace::new(Vector2::new(0.0, 1.0), Vector2::zeros()).unwrap();
/// let guard = NonPenetrationGuard::new(0.0_f64).unwrap();
/// let (mut x, mut v) = (Vector2::new(0.3, -0.1), Vector2::new(1.0, -2.0));
/// assert!(guard.apply(&floor, &mut x, &mut v));
/// assert!(x.y >= 0.0 && x.y < 1e-12, "back on the wall (a few ulps inside the fluid)");
/// assert_eq!(v, Vector2::new(1.0, 0.0), "the velocity into the wall is gone");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonPenetrationGuard<T> {
    margin: T,
}

/// Projections per activation: one is exact for exact SDFs; CSG bounds may
/// need a few more to reach the margin.
const PROJECTIONS: usize = 4;

impl<T: Real> NonPenetrationGuard<T> {
    /// A guard keeping particles at least `margin >= 0` from the wall.
    pub fn new(margin: T) -> Result<Self, ParameterError> {
        let m = margin.as_f64();
        if !(m.is_finite() && m >= 0.0) {
            return Err(ParameterError::new("margin", "must be finite and >= 0", m));
        }
        Ok(Self { margin })
    }

    /// The distance kept from the wall.
    pub fn margin(&self) -> T {
        self.margin
    }

    /// Applies the guard to one particle; `true` if it acted.
    pub fn apply<S: Sdf<T, D> + ?Sized, const D: usize>(
        &self,
        sdf: &S,
        x: &mut SVector<T, D>,
        v: &mut SVector<T, D>,
    ) -> bool {
        let (mut phi, mut n) = sdf.distance_and_gradient(x);
        if phi >= self.margin {
            return false;
        }
        // Aim a few ulps of |x| past the margin, so that rounding in phi
        // cannot leave the particle a hair inside.
        let slack = T::of(4.0) * T::EPS * (T::one() + x.norm());
        for _ in 0..PROJECTIONS {
            *x += n * (self.margin + slack - phi);
            (phi, n) = sdf.distance_and_gradient(x);
            if phi >= self.margin {
                break;
            }
        }
        let vn = v.dot(&n);
        if vn < T::zero() {
            *v -= n * vn;
        }
        true
    }
}
