//! A kernel's constants, for backends that evaluate the kernels themselves.

use super::KernelKind;
use super::scale::Scale;
use crate::constants::{CUBIC_SPLINE, Normalisation, POLY6, SPIKY, VISCOSITY, WENDLAND_C2};
use crate::{ParameterError, Real};

/// The constants every kernel of this crate is written with, `W(r) =
/// w f(r / h)`, `(1/r) dW/dr = l f'(q) / q` and `lap W = l g(q)`: what a
/// backend that evaluates the kernels itself (the GPU's shaders) needs, in
/// the same rounding as the kernels here (the powers of h formed in f64).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelCoefficients<T> {
    /// The support h.
    pub h: T,
    /// `1 / h`.
    pub inv_h: T,
    /// `sigma_D / h^D`.
    pub w: T,
    /// `sigma_D / h^(D+2)`.
    pub l: T,
}

impl KernelKind {
    /// The kernel's normalisation constants.
    #[must_use]
    pub const fn normalisation(self) -> Normalisation {
        match self {
            KernelKind::Spiky => SPIKY,
            KernelKind::Poly6 => POLY6,
            KernelKind::Viscosity => VISCOSITY,
            KernelKind::CubicSpline => CUBIC_SPLINE,
            KernelKind::WendlandC2 => WENDLAND_C2,
        }
    }

    /// The constants of this kernel with support `h` in dimension `D`.
    ///
    /// # Example
    /// ```
    /// use sph_core::kernels::{AnyKernel, Kernel, KernelKind};
    /// let c = KernelKind::Spiky.coefficients::<f64, 2>(0.5).unwrap();
    /// let k = AnyKernel::<f64, 2>::new(KernelKind::Spiky, 0.5).unwrap();
    /// assert_eq!(k.w(0.0), c.w); // W(0) = w (1 - 0)^3
    /// ```
    pub fn coefficients<T: Real, const D: usize>(
        self,
        h: T,
    ) -> Result<KernelCoefficients<T>, ParameterError> {
        let s = Scale::new::<D>(h, self.normalisation())?;
        Ok(KernelCoefficients {
            h: s.h,
            inv_h: s.inv_h,
            w: s.w,
            l: s.l,
        })
    }
}
