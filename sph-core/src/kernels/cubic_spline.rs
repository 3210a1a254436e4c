//! The cubic B-spline kernel.

use super::kernel::{Kernel, KernelLaplacian};
use super::scale::Scale;
use crate::Real;
use crate::constants::CUBIC_SPLINE;
use crate::lanes::{Lanes, Simd};

/// The cubic B-spline kernel of Monaghan (1992), "Smoothed particle
/// hydrodynamics", written with support h (q = r / h in [0, 1]):
/// `f(q) = 6 (q^3 - q^2) + 1` for `q <= 1/2`, `2 (1 - q)^3` for `q > 1/2`;
/// `sigma_2 = 40 / (7 pi)`, `sigma_3 = 8 / pi`. Its second derivative has a
/// kink at q = 1/2 but is defined everywhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicSpline<T, const D: usize> {
    s: Scale<T>,
}

impl<T: Real, const D: usize> CubicSpline<T, D> {
    /// The kernel with support `h`; an error if h is not finite and positive.
    pub fn new(h: T) -> Result<Self, crate::ParameterError> {
        Ok(Self {
            s: Scale::new::<D>(h, CUBIC_SPLINE)?,
        })
    }
}

impl<T: Real, const D: usize> Kernel<T, D> for CubicSpline<T, D> {
    #[inline]
    fn support(&self) -> T {
        self.s.h
    }

    #[inline]
    fn w(&self, r: T) -> T {
        let half = T::of(0.5);
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        if q <= half {
            self.s.w * (T::of(6.0) * (q * q * q - q * q) + T::one())
        } else {
            let a = T::one() - q;
            self.s.w * T::of(2.0) * a * a * a
        }
    }

    #[inline(always)]
    fn w_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        let (q, inside) = self.s.inside_lanes(l, r);
        let (one, w) = (l.splat(T::one()), l.splat(self.s.w));
        let q2 = l.mul(q, q);
        let near = l.mul(
            w,
            l.add(l.mul(l.splat(T::of(6.0)), l.sub(l.mul(q2, q), q2)), one),
        );
        let a = l.sub(one, q);
        let far = l.mul(l.mul(l.mul(l.mul(w, l.splat(T::of(2.0))), a), a), a);
        let inner = l.less_equal(q, l.splat(T::of(0.5)));
        l.select(inside, l.select(inner, near, far), l.splat(T::zero()))
    }

    #[inline(always)]
    fn grad_factor_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        let (q, inside) = self.s.inside_lanes(l, r);
        let near = l.mul(
            l.splat(self.s.l * T::of(6.0)),
            l.sub(l.mul(l.splat(T::of(3.0)), q), l.splat(T::of(2.0))),
        );
        let a = l.sub(l.splat(T::one()), q);
        let far = l.div(l.mul(l.mul(l.splat(-self.s.l * T::of(6.0)), a), a), q);
        let inner = l.less_equal(q, l.splat(T::of(0.5)));
        l.select(inside, l.select(inner, near, far), l.splat(T::zero()))
    }

    #[inline]
    fn dw_dr(&self, r: T) -> T {
        let half = T::of(0.5);
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        if q <= half {
            self.s.g * T::of(6.0) * q * (T::of(3.0) * q - T::of(2.0))
        } else {
            let a = T::one() - q;
            -self.s.g * T::of(6.0) * a * a
        }
    }

    #[inline]
    fn grad_factor(&self, r: T) -> T {
        let half = T::of(0.5);
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        if q <= half {
            // f'(q)/q = 6 (3 q - 2), finite at the centre.
            self.s.l * T::of(6.0) * (T::of(3.0) * q - T::of(2.0))
        } else {
            let a = T::one() - q;
            -self.s.l * T::of(6.0) * a * a / q
        }
    }
}

impl<T: Real, const D: usize> KernelLaplacian<T, D> for CubicSpline<T, D> {
    #[inline]
    fn laplacian_w(&self, r: T) -> T {
        let half = T::of(0.5);
        let dm1 = T::of(D as f64 - 1.0);
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        if q <= half {
            // f'' = 36 q - 12; f'/q = 18 q - 12 (finite at q = 0).
            self.s.l * (T::of(36.0) * q - T::of(12.0) + dm1 * (T::of(18.0) * q - T::of(12.0)))
        } else {
            let a = T::one() - q;
            // f'' = 12 (1 - q); f'/q = -6 (1 - q)^2 / q.
            self.s.l * (T::of(12.0) * a - dm1 * T::of(6.0) * a * a / q)
        }
    }
}
