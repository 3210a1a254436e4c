//! The seed program's penalty boundary.

use nalgebra::SVector;
use sph_core::{ParameterError, Real};

/// The penalty force of the seed program (after the Dartmouth COSC 89.18
/// starter code): a spring of stiffness `k_s` pushes a particle of radius
/// `r` out of the wall when it comes closer than r,
/// `f = k_s (r - phi) grad phi * rho` for `phi < r`, zero otherwise. The
/// factor rho makes the acceleration `f / rho = k_s (r - phi) grad phi`
/// independent of the particle's density.
///
/// # Example
/// ```
/// use sph_boundaries::Penalty;
/// use nalgebra::Vector2;
/// let wall = Penalty::new(100.0_f64, 0.1).unwrap();
/// let up = Vector2::new(0.0, 1.0);
/// assert_eq!(wall.acceleration(0.2, &up), Vector2::zeros()); // far: nothing
/// assert!((wall.acceleration(0.05, &up).y - 5.0).abs() < 1e-12); // 100 * (0.1 - 0.05)
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Penalty<T> {
    stiffness: T,
    radius: T,
}

impl<T: Real> Penalty<T> {
    /// A penalty wall; stiffness and radius must be finite and > 0.
    pub fn new(stiffness: T, radius: T) -> Result<Self, ParameterError> {
        for (name, v) in [("stiffness", stiffness), ("particle_radius", radius)] {
            let f = v.as_f64();
            if !(f.is_finite() && f > 0.0) {
                return Err(ParameterError::new(name, "must be finite and > 0", f));
            }
        }
        Ok(Self { stiffness, radius })
    }

    /// The particle radius r: the wall acts only for `phi < r`.
    pub fn range(&self) -> T {
        self.radius
    }

    /// Acceleration `k_s (r - phi) grad phi` for `phi < r`, else zero.
    #[inline]
    pub fn acceleration<const D: usize>(&self, phi: T, grad: &SVector<T, D>) -> SVector<T, D> {
        if phi < self.radius {
            grad * (self.stiffness * (self.radius - phi))
        } else {
            SVector::zeros()
        }
    }

    /// Force per unit volume, `rho` times [`acceleration`](Self::acceleration).
    #[inline]
    pub fn force<const D: usize>(&self, phi: T, grad: &SVector<T, D>, rho: T) -> SVector<T, D> {
        self.acceleration(phi, grad) * rho
    }
}
