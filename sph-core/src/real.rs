//! The scalar type: `f32` or `f64`, sealed.

use nalgebra::RealField;
use std::fmt::{Debug, Display};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A floating-point scalar sph computes in: `f32` or `f64`, nothing else.
///
/// It is nalgebra's [`RealField`] plus `Copy` and [`bytemuck::Pod`] (so that
/// particle arrays can be uploaded to a GPU as they are). The trait is sealed:
/// every constant that depends on the precision lives in
/// [`crate::constants`], written for exactly these two types.
///
/// # Example
/// ```
/// use sph_core::Real;
/// fn half<T: Real>(x: T) -> T { x * T::of(0.5) }
/// assert_eq!(half(3.0_f32), 1.5);
/// assert_eq!(half(3.0_f64).as_f64(), 1.5);
/// ```
pub trait Real:
    RealField
    + Copy
    + bytemuck::Pod
    + Send
    + Sync
    + Debug
    + Display
    + Default
    + crate::lanes::LaneReal
    + sealed::Sealed
{
    /// `"f32"` or `"f64"`, as written in scene files and on the command line.
    const NAME: &'static str;
    /// Machine epsilon of the type.
    const EPS: Self;

    /// Converts an `f64` (a literal, a scene value) to this precision,
    /// rounding to nearest.
    fn of(x: f64) -> Self;
    /// Widens (or keeps) this value as an `f64`.
    fn as_f64(self) -> f64;
    /// Whether the value is neither infinite nor NaN.
    fn finite(self) -> bool;
    /// `x` in this precision where it is one of its numbers exactly (bit
    /// for bit, so the sign of zero too); `None` for an `f64` that `f32`
    /// cannot hold. A resumed state must be the saved one, not a rounding
    /// of it.
    #[must_use]
    fn exactly(x: f64) -> Option<Self> {
        let t = Self::of(x);
        (t.as_f64().to_bits() == x.to_bits()).then_some(t)
    }
}

impl Real for f32 {
    const NAME: &'static str = "f32";
    const EPS: Self = f32::EPSILON;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn as_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl Real for f64 {
    const NAME: &'static str = "f64";
    const EPS: Self = f64::EPSILON;
    #[inline(always)]
    fn of(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn as_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_round_trip_exactly_representable_values() {
        assert_eq!(f32::of(0.25).as_f64(), 0.25);
        assert_eq!(f64::of(1e300).as_f64(), 1e300);
        assert!(
            !f32::of(1e300).finite(),
            "overflow to f32 must be detectable"
        );
    }

    #[test]
    fn exactly_takes_only_the_precisions_own_numbers() {
        assert_eq!(f32::exactly(0.25), Some(0.25));
        assert_eq!(f32::exactly(f64::from(0.1f32)), Some(0.1f32));
        assert_eq!(f32::exactly(0.1), None, "0.1 in f64 is no f32");
        assert_eq!(f32::exactly(1e300), None);
        assert!(f32::exactly(-0.0).is_some_and(|z| z.is_sign_negative()));
        assert_eq!(f64::exactly(0.1), Some(0.1));
    }
}
