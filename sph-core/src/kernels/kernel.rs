//! The kernel traits.

use crate::Real;
use crate::lanes::{Lanes, Simd};
use nalgebra::SVector;
use std::fmt::Debug;

/// A radially symmetric smoothing kernel with compact support `h`.
///
/// Contract (checked for every kernel by the property tests in
/// `sph-core/tests/kernel_properties.rs`): the integral of W over the ball of
/// radius h is 1; W >= 0; W and its derivatives are 0 for r >= h; every
/// method returns a finite value for every r >= 0, r = 0 included.
///
/// # Example
/// ```
/// use sph_core::kernels::{Kernel, Spiky};
/// use nalgebra::Vector2;
/// let k = Spiky::<f64, 2>::new(0.5).unwrap();
/// assert!(k.w(0.0) > 0.0);
/// assert_eq!(k.w(0.5), 0.0);
/// let g = k.grad_w(&Vector2::new(0.1, 0.0));
/// assert!(g.x < 0.0, "spiky gradient points towards the centre");
/// ```
pub trait Kernel<T: Real, const D: usize>: Copy + Debug + Send + Sync {
    /// The support radius h: W(r) = 0 for r >= h.
    fn support(&self) -> T;

    /// W at distance `r >= 0`.
    fn w(&self, r: T) -> T;

    /// [`w`](Self::w) lane by lane under the instruction set `S`: bitwise
    /// `w`'s values (the same operations in the same order, the support
    /// test as a mask; tested for every kernel by
    /// `sph-core/tests/kernel_lanes.rs`). The default calls `w` on each
    /// lane; kernels with a polynomial form override it.
    #[inline(always)]
    fn w_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        l.each(r, |r| self.w(r))
    }

    /// The radial derivative dW/dr at distance `r >= 0`.
    fn dw_dr(&self, r: T) -> T;

    /// `(1/r) dW/dr`, so that `grad W = r_vec * grad_factor(|r_vec|)`. At
    /// r = 0 it is the finite limit for kernels smooth at the centre, and 0
    /// for those with a cusp (spiky, viscosity). Kernels override it where
    /// the division by r cancels analytically (it is the force loop's
    /// inner-most cost).
    #[inline]
    fn grad_factor(&self, r: T) -> T {
        if r > T::zero() {
            self.dw_dr(r) / r
        } else {
            T::zero()
        }
    }

    /// [`grad_factor`](Self::grad_factor) lane by lane under `S`, bitwise
    /// its values as [`w_lanes`](Self::w_lanes) is `w`'s. The default calls
    /// `grad_factor` on each lane.
    #[inline(always)]
    fn grad_factor_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        l.each(r, |r| self.grad_factor(r))
    }

    /// The gradient of W with respect to the first point, at offset
    /// `r = x_i - x_j`: `dW/dr * r / |r|`. Zero at `r = 0`, where the kernels
    /// with a cusp (spiky) have no gradient and symmetry gives zero net force.
    #[inline]
    fn grad_w(&self, r: &SVector<T, D>) -> SVector<T, D> {
        r * self.grad_factor(r.norm())
    }
}

/// A kernel whose Laplacian is defined everywhere on its support (the spiky
/// kernel's is not: it diverges at r = 0).
pub trait KernelLaplacian<T: Real, const D: usize>: Kernel<T, D> {
    /// The Laplacian of W at distance `r >= 0`.
    fn laplacian_w(&self, r: T) -> T;
}
