//! The viscosity kernel.

use super::kernel::{Kernel, KernelLaplacian};
use super::scale::Scale;
use crate::Real;
use crate::constants::{VISCOSITY, singular_q_floor};

/// The viscosity kernel of Mueller, Charypar & Gross (2003), "Particle-based
/// fluid simulation for interactive applications", built so that its
/// Laplacian is positive and linear, `45 / (pi h^6) (h - r)` in 3D.
///
/// 3D: `W = 15 / (2 pi h^3) (-q^3/2 + q^2 + 1/(2q) - 1)`.
/// 2D (the same construction redone in two dimensions: Laplacian
/// proportional to h - r, W(h) = W'(h) = 0, unit integral):
/// `W = 40 / (pi h^2) (q^2/4 - q^3/9 - 5/36 + ln(1/q)/6)`, Laplacian
/// `40 / (pi h^5) (h - r)`.
///
/// W is singular at r = 0 and is never used there by the solvers (the
/// viscosity force uses only the Laplacian). So that it still returns finite
/// values, W and dW/dr are held at their value at
/// [`singular_q_floor`](crate::constants::singular_q_floor) below it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscosity<T, const D: usize> {
    s: Scale<T>,
}

impl<T: Real, const D: usize> Viscosity<T, D> {
    /// The kernel with support `h`; an error if h is not finite and positive.
    pub fn new(h: T) -> Result<Self, crate::ParameterError> {
        Ok(Self {
            s: Scale::new::<D>(h, VISCOSITY)?,
        })
    }

    /// q inside the support, held at the floor near the singular centre.
    #[inline(always)]
    fn held_q(&self, r: T) -> Option<T> {
        let q = self.s.inside(r)?;
        let floor = singular_q_floor::<T>();
        Some(if q < floor { floor } else { q })
    }
}

impl<T: Real, const D: usize> Kernel<T, D> for Viscosity<T, D> {
    #[inline]
    fn support(&self) -> T {
        self.s.h
    }

    #[inline]
    fn w(&self, r: T) -> T {
        let Some(q) = self.held_q(r) else {
            return T::zero();
        };
        let f = if D == 2 {
            q * q / T::of(4.0) - q * q * q / T::of(9.0) - T::of(5.0 / 36.0) - q.ln() / T::of(6.0)
        } else {
            -q * q * q / T::of(2.0) + q * q + T::one() / (T::of(2.0) * q) - T::one()
        };
        // Round-off near q = 1 can make f a hair negative; W >= 0 exactly.
        self.s.w * f.max(T::zero())
    }

    #[inline]
    fn dw_dr(&self, r: T) -> T {
        let Some(q) = self.held_q(r) else {
            return T::zero();
        };
        let df = if D == 2 {
            q / T::of(2.0) - q * q / T::of(3.0) - T::one() / (T::of(6.0) * q)
        } else {
            -T::of(1.5) * q * q + T::of(2.0) * q - T::one() / (T::of(2.0) * q * q)
        };
        self.s.g * df.min(T::zero())
    }
}

impl<T: Real, const D: usize> KernelLaplacian<T, D> for Viscosity<T, D> {
    #[inline]
    fn laplacian_w(&self, r: T) -> T {
        let Some(q) = self.s.inside(r) else {
            return T::zero();
        };
        // Dimensionless Laplacian: 1 - q in 2D (sigma 40/pi), 6 (1 - q) in
        // 3D (sigma 15/(2 pi), so 45/pi overall).
        let c = if D == 2 { T::one() } else { T::of(6.0) };
        self.s.l * c * (T::one() - q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laplacian_matches_mueller_3d_formula() {
        let h = 0.4_f64;
        let r = 0.1;
        let k = Viscosity::<f64, 3>::new(h).unwrap();
        let want = 45.0 / (std::f64::consts::PI * h.powi(6)) * (h - r);
        assert!((k.laplacian_w(r) - want).abs() < 1e-12 * want);
    }

    #[test]
    fn laplacian_matches_2d_formula() {
        let h = 0.4_f64;
        let r = 0.1;
        let k = Viscosity::<f64, 2>::new(h).unwrap();
        let want = 40.0 / (std::f64::consts::PI * h.powi(5)) * (h - r);
        assert!((k.laplacian_w(r) - want).abs() < 1e-12 * want);
    }

    #[test]
    fn singular_centre_is_finite() {
        let k = Viscosity::<f32, 3>::new(1e-4).unwrap();
        assert!(k.w(0.0).is_finite() && k.dw_dr(0.0).is_finite());
    }
}
