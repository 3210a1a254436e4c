//! The spiky kernel.

use super::kernel::Kernel;
use super::scale::Scale;
use crate::Real;
use crate::constants::SPIKY;
use crate::lanes::{Lanes, Simd};

/// The spiky kernel of Desbrun & Gascuel (1996), as used by Mueller et al.
/// (2003) for the pressure gradient: `W = sigma_D / h^D (1 - r/h)^3`, with
/// `sigma_2 = 10/pi`, `sigma_3 = 15/pi`. Its gradient does not vanish at the
/// centre, so particles under pressure do not clump. No Laplacian: it diverges
/// at r = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spiky<T, const D: usize> {
    s: Scale<T>,
}

impl<T: Real, const D: usize> Spiky<T, D> {
    /// The kernel with support `h`; an error if h is not finite and positive.
    pub fn new(h: T) -> Result<Self, crate::ParameterError> {
        Ok(Self {
            s: Scale::new::<D>(h, SPIKY)?,
        })
    }
}

impl<T: Real, const D: usize> Kernel<T, D> for Spiky<T, D> {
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
        self.s.w * a * a * a
    }

    #[inline(always)]
    fn w_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        let (q, inside) = self.s.inside_lanes(l, r);
        let a = l.sub(l.splat(T::one()), q);
        let w = l.mul(l.mul(l.mul(l.splat(self.s.w), a), a), a);
        l.select(inside, w, l.splat(T::zero()))
    }

    #[inline]
    fn dw_dr(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        let a = T::one() - q;
        -T::of(3.0) * self.s.g * a * a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_value_matches_the_2d_formula() {
        // 10 / (pi h^5) (h - 0)^3 = 10 / (pi h^2)
        let h = 0.8_f64;
        let k = Spiky::<f64, 2>::new(h).unwrap();
        let want = 10.0 / (std::f64::consts::PI * h * h);
        assert!((k.w(0.0) - want).abs() < 1e-12 * want);
    }

    #[test]
    fn rejects_non_positive_support() {
        assert!(Spiky::<f32, 3>::new(0.0).is_err());
        assert!(Spiky::<f32, 3>::new(f32::NAN).is_err());
    }
}
