//! Powers of h shared by every kernel.

use crate::Real;
use crate::constants::{Normalisation, assert_dimension};
use crate::lanes::{Lanes, Simd};

/// `sigma / h^D`, `sigma / h^(D+1)` and `sigma / h^(D+2)` for one kernel and
/// one h, formed in `f64` and then rounded, so that extreme h do not
/// overflow or lose precision in `f32`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Scale<T> {
    pub h: T,
    pub inv_h: T,
    /// Multiplies the shape f(q) to give W.
    pub w: T,
    /// Multiplies f'(q) to give dW/dr.
    pub g: T,
    /// Multiplies the dimensionless Laplacian to give the Laplacian.
    pub l: T,
}

impl<T: Real> Scale<T> {
    /// Builds the scale, or says why h is not a support radius.
    pub fn new<const D: usize>(h: T, sigma: Normalisation) -> Result<Self, crate::ParameterError> {
        assert_dimension::<D>();
        let hf = h.as_f64();
        if !(hf.is_finite() && hf > 0.0) {
            return Err(crate::ParameterError::new(
                "h",
                "must be finite and > 0",
                hf,
            ));
        }
        let s = sigma.for_dim::<D>();
        let hd = hf.powi(D as i32);
        let scale = Self {
            h,
            inv_h: T::of(1.0 / hf),
            w: T::of(s / hd),
            g: T::of(s / (hd * hf)),
            l: T::of(s / (hd * hf * hf)),
        };
        if [scale.inv_h, scale.w, scale.g, scale.l]
            .iter()
            .all(|v| v.finite() && *v > T::zero())
        {
            Ok(scale)
        } else {
            Err(crate::ParameterError::new(
                "h",
                &format!(
                    "is outside the range {} can represent kernel values for",
                    T::NAME
                ),
                hf,
            ))
        }
    }

    /// [`inside`](Self::inside) by lanes: `q` and the mask of the lanes
    /// inside the support (the same comparisons).
    #[inline(always)]
    pub fn inside_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> (T::V<S>, T::M<S>) {
        let q = l.mul(r, l.splat(self.inv_h));
        let inside = l.and(
            l.less_than(r, l.splat(self.h)),
            l.less_than(q, l.splat(T::one())),
        );
        (q, inside)
    }

    /// `Some(q)` strictly inside the support, `None` for `r >= h` (tested
    /// on r itself, so that `W(h)` is exactly 0 whatever the rounding of q).
    #[inline(always)]
    pub fn inside(&self, r: T) -> Option<T> {
        let q = r * self.inv_h;
        (r < self.h && q < T::one()).then_some(q)
    }
}
