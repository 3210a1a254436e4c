//! The Wendland C2 kernel.

use super::kernel::{Kernel, KernelLaplacian};
use super::scale::Scale;
use crate::Real;
use crate::constants::WENDLAND_C2;
use crate::lanes::{Lanes, Simd};

/// The Wendland C2 kernel (Wendland 1995, "Piecewise polynomial, positive
/// definite and compactly supported radial functions of minimal degree"),
/// support h: `f(q) = (1 - q)^4 (1 + 4 q)`, `sigma_2 = 7 / pi`,
/// `sigma_3 = 21 / (2 pi)`. Positive definite Fourier transform, so no pairing
/// instability.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WendlandC2<T, const D: usize> {
    s: Scale<T>,
}

impl<T: Real, const D: usize> WendlandC2<T, D> {
    /// The kernel with support `h`; an error if h is not finite and positive.
    pub fn new(h: T) -> Result<Self, crate::ParameterError> {
        Ok(Self {
            s: Scale::new::<D>(h, WENDLAND_C2)?,
        })
    }
}

impl<T: Real, const D: usize> Kernel<T, D> for WendlandC2<T, D> {
    #[inline]
    fn support(&self) -> T {
        self.s.h
    }

    #[inline]
    fn w(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        let a = T::one() - q;
        let a2 = a * a;
        self.s.w * a2 * a2 * (T::one() + T::of(4.0) * q)
    }

    #[inline(always)]
    fn w_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        let (q, inside) = self.s.inside_lanes(l, r);
        let a = l.sub(l.splat(T::one()), q);
        let a2 = l.mul(a, a);
        let w = l.mul(
            l.mul(l.mul(l.splat(self.s.w), a2), a2),
            l.add(l.splat(T::one()), l.mul(l.splat(T::of(4.0)), q)),
        );
        l.select(inside, w, l.splat(T::zero()))
    }

    #[inline(always)]
    fn grad_factor_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        let (q, inside) = self.s.inside_lanes(l, r);
        let a = l.sub(l.splat(T::one()), q);
        let c = l.splat(-self.s.l * T::of(20.0));
        let g = l.mul(l.mul(l.mul(c, a), a), a);
        l.select(inside, g, l.splat(T::zero()))
    }

    #[inline]
    fn dw_dr(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        let a = T::one() - q;
        -self.s.g * T::of(20.0) * q * a * a * a
    }

    #[inline]
    fn grad_factor(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        // f'(q)/q = -20 (1 - q)^3, and (1/r) dW/dr = sigma/h^(D+2) f'(q)/q.
        let a = T::one() - q;
        -self.s.l * T::of(20.0) * a * a * a
    }
}

impl<T: Real, const D: usize> KernelLaplacian<T, D> for WendlandC2<T, D> {
    #[inline]
    fn laplacian_w(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        let a = T::one() - q;
        // f'' = -20 a^2 (1 - 4 q); f'/q = -20 a^3.
        let dm1 = T::of(D as f64 - 1.0);
        self.s.l
            * (-T::of(20.0) * a * a * (T::one() - T::of(4.0) * q) - dm1 * T::of(20.0) * a * a * a)
    }
}
