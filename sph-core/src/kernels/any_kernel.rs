//! Kernels chosen at run time, from a scene.

use super::{
    CubicSpline, Kernel, KernelKind, KernelLaplacian, Poly6, Spiky, Viscosity, WendlandC2,
};
use crate::Real;
use crate::lanes::{Lanes, Simd};

/// Any kernel, chosen by [`KernelKind`] at run time. The match per call is
/// predictable (the same arm every time) and costs little next to the
/// kernel's arithmetic.
///
/// # Example
/// ```
/// use sph_core::kernels::{AnyKernel, Kernel, KernelKind};
/// let k = AnyKernel::<f32, 3>::new(KernelKind::WendlandC2, 0.1).unwrap();
/// assert!(k.w(0.05) > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyKernel<T, const D: usize> {
    /// See [`Spiky`].
    Spiky(Spiky<T, D>),
    /// See [`Poly6`].
    Poly6(Poly6<T, D>),
    /// See [`Viscosity`].
    Viscosity(Viscosity<T, D>),
    /// See [`CubicSpline`].
    CubicSpline(CubicSpline<T, D>),
    /// See [`WendlandC2`].
    WendlandC2(WendlandC2<T, D>),
}

impl<T: Real, const D: usize> AnyKernel<T, D> {
    /// The kernel `kind` with support `h`.
    pub fn new(kind: KernelKind, h: T) -> Result<Self, crate::ParameterError> {
        Ok(match kind {
            KernelKind::Spiky => Self::Spiky(Spiky::new(h)?),
            KernelKind::Poly6 => Self::Poly6(Poly6::new(h)?),
            KernelKind::Viscosity => Self::Viscosity(Viscosity::new(h)?),
            KernelKind::CubicSpline => Self::CubicSpline(CubicSpline::new(h)?),
            KernelKind::WendlandC2 => Self::WendlandC2(WendlandC2::new(h)?),
        })
    }

    /// Which kernel this is.
    #[must_use]
    pub fn kind(&self) -> KernelKind {
        match self {
            Self::Spiky(_) => KernelKind::Spiky,
            Self::Poly6(_) => KernelKind::Poly6,
            Self::Viscosity(_) => KernelKind::Viscosity,
            Self::CubicSpline(_) => KernelKind::CubicSpline,
            Self::WendlandC2(_) => KernelKind::WendlandC2,
        }
    }
}

/// A computation generic over the kernel type, run by
/// [`AnyKernel::visit`]: the match on the kernel happens once, outside the
/// caller's loop, and the loop itself is monomorphised per kernel.
pub trait KernelVisitor<T: Real, const D: usize> {
    /// What the computation returns.
    type Output;
    /// Runs the computation with the concrete kernel.
    fn visit<K: Kernel<T, D>>(self, kernel: &K) -> Self::Output;
}

impl<T: Real, const D: usize> AnyKernel<T, D> {
    /// Runs `v` with the concrete kernel inside.
    #[inline]
    pub fn visit<V: KernelVisitor<T, D>>(&self, v: V) -> V::Output {
        match self {
            Self::Spiky(k) => v.visit(k),
            Self::Poly6(k) => v.visit(k),
            Self::Viscosity(k) => v.visit(k),
            Self::CubicSpline(k) => v.visit(k),
            Self::WendlandC2(k) => v.visit(k),
        }
    }
}

macro_rules! dispatch {
    ($self:expr, $k:ident => $e:expr, [$($v:ident),*]) => {
        match $self { $(Self::$v($k) => $e,)* }
    };
}

impl<T: Real, const D: usize> Kernel<T, D> for AnyKernel<T, D> {
    #[inline]
    fn support(&self) -> T {
        dispatch!(self, k => k.support(), [Spiky, Poly6, Viscosity, CubicSpline, WendlandC2])
    }
    #[inline]
    fn w(&self, r: T) -> T {
        dispatch!(self, k => k.w(r), [Spiky, Poly6, Viscosity, CubicSpline, WendlandC2])
    }
    #[inline(always)]
    fn w_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        dispatch!(self, k => k.w_lanes(l, r), [Spiky, Poly6, Viscosity, CubicSpline, WendlandC2])
    }
    #[inline]
    fn dw_dr(&self, r: T) -> T {
        dispatch!(self, k => k.dw_dr(r), [Spiky, Poly6, Viscosity, CubicSpline, WendlandC2])
    }
    #[inline]
    fn grad_factor(&self, r: T) -> T {
        dispatch!(self, k => k.grad_factor(r), [Spiky, Poly6, Viscosity, CubicSpline, WendlandC2])
    }
    #[inline(always)]
    fn grad_factor_lanes<S: Simd>(&self, l: Lanes<S, T>, r: T::V<S>) -> T::V<S> {
        dispatch!(self, k => k.grad_factor_lanes(l, r), [Spiky, Poly6, Viscosity, CubicSpline, WendlandC2])
    }
}

/// Any kernel that has a Laplacian: every [`KernelKind`] but spiky. The
/// viscosity role takes one of these, so a scene cannot ask for a Laplacian
/// that does not exist.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyLaplacianKernel<T, const D: usize> {
    /// See [`Poly6`].
    Poly6(Poly6<T, D>),
    /// See [`Viscosity`].
    Viscosity(Viscosity<T, D>),
    /// See [`CubicSpline`].
    CubicSpline(CubicSpline<T, D>),
    /// See [`WendlandC2`].
    WendlandC2(WendlandC2<T, D>),
}

impl<T: Real, const D: usize> AnyLaplacianKernel<T, D> {
    /// The kernel `kind` with support `h`; an error for spiky, which has no
    /// Laplacian at r = 0.
    pub fn new(kind: KernelKind, h: T) -> Result<Self, crate::ParameterError> {
        Ok(match kind {
            KernelKind::Spiky => {
                return Err(crate::ParameterError::plain(
                    "kernel",
                    "spiky has no Laplacian at r = 0; use viscosity, poly6, cubic-spline or wendland-c2",
                ));
            }
            KernelKind::Poly6 => Self::Poly6(Poly6::new(h)?),
            KernelKind::Viscosity => Self::Viscosity(Viscosity::new(h)?),
            KernelKind::CubicSpline => Self::CubicSpline(CubicSpline::new(h)?),
            KernelKind::WendlandC2 => Self::WendlandC2(WendlandC2::new(h)?),
        })
    }

    /// Which kernel this is.
    #[must_use]
    pub fn kind(&self) -> KernelKind {
        match self {
            Self::Poly6(_) => KernelKind::Poly6,
            Self::Viscosity(_) => KernelKind::Viscosity,
            Self::CubicSpline(_) => KernelKind::CubicSpline,
            Self::WendlandC2(_) => KernelKind::WendlandC2,
        }
    }
}

impl<T: Real, const D: usize> Kernel<T, D> for AnyLaplacianKernel<T, D> {
    #[inline]
    fn support(&self) -> T {
        dispatch!(self, k => k.support(), [Poly6, Viscosity, CubicSpline, WendlandC2])
    }
    #[inline]
    fn w(&self, r: T) -> T {
        dispatch!(self, k => k.w(r), [Poly6, Viscosity, CubicSpline, WendlandC2])
    }
    #[inline]
    fn dw_dr(&self, r: T) -> T {
        dispatch!(self, k => k.dw_dr(r), [Poly6, Viscosity, CubicSpline, WendlandC2])
    }
    #[inline]
    fn grad_factor(&self, r: T) -> T {
        dispatch!(self, k => k.grad_factor(r), [Poly6, Viscosity, CubicSpline, WendlandC2])
    }
}

impl<T: Real, const D: usize> KernelLaplacian<T, D> for AnyLaplacianKernel<T, D> {
    #[inline]
    fn laplacian_w(&self, r: T) -> T {
        dispatch!(self, k => k.laplacian_w(r), [Poly6, Viscosity, CubicSpline, WendlandC2])
    }
}
