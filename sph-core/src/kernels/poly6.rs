//! The poly6 kernel.

use super::kernel::{Kernel, KernelLaplacian};
use super::scale::Scale;
use crate::Real;
use crate::constants::POLY6;
use crate::lanes::{Lanes, Simd};

/// The poly6 kernel of Mueller et al. (2003), their density kernel:
/// `W = sigma_D / h^D (1 - q^2)^3`, `sigma_2 = 4/pi`, `sigma_3 = 315/(64 pi)`.
/// Smooth, with zero gradient at the centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poly6<T, const D: usize> {
    s: Scale<T>,
}

impl<T: Real, const D: usize> Poly6<T, D> {
    /// The kernel with support `h`; an error if h is not finite and positive.
    pub fn new(h: T) -> Result<Self, crate::ParameterError> {
        Ok(Self {
            s: Scale::new::<D>(h, POLY6)?,
        })
    }
}

impl<T: Real, const D: usize> Kernel<T, D> for Poly6<T, D> {
    #[inline]
    fn support(&self) -> T {
        self.s.h
    }

    #[inline]
    fn w(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        let a = T::one() - q * q;
        self.s.w * a * a * a
    }

    #[inline(always)]
    fn w_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        let (q, inside) = self.s.inside_lanes(l, r);
        let a = l.sub(l.splat(T::one()), l.mul(q, q));
        let w = l.mul(l.mul(l.mul(l.splat(self.s.w), a), a), a);
        l.select(inside, w, l.splat(T::zero()))
    }

    #[inline(always)]
    fn grad_factor_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        let (q, inside) = self.s.inside_lanes(l, r);
        let a = l.sub(l.splat(T::one()), l.mul(q, q));
        let g = l.mul(l.mul(l.splat(-T::of(6.0) * self.s.l), a), a);
        l.select(inside, g, l.splat(T::zero()))
    }

    #[inline]
    fn dw_dr(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        let a = T::one() - q * q;
        -T::of(6.0) * self.s.g * q * a * a
    }

    #[inline]
    fn grad_factor(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        let a = T::one() - q * q;
        -T::of(6.0) * self.s.l * a * a
    }
}

impl<T: Real, const D: usize> KernelLaplacian<T, D> for Poly6<T, D> {
    #[inline]
    fn laplacian_w(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        let a = T::one() - q * q;
        // f'' + (D - 1) f'/q with f'/q = -6 a^2, f'' = -6 a^2 + 24 q^2 a.
        let d = T::of(D as f64);
        self.s.l * (-T::of(6.0) * d * a * a + T::of(24.0) * q * q * a)
    }
}
