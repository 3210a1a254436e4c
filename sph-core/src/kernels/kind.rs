//! Kernel names, as written in scene files.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Which kernel a role (density, pressure gradient, viscosity) uses.
/// Written in scene files as a kebab-case string: `"spiky"`, `"poly6"`,
/// `"viscosity"`, `"cubic-spline"`, `"wendland-c2"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    /// [`Spiky`](super::Spiky): W and grad W, no Laplacian.
    Spiky,
    /// [`Poly6`](super::Poly6).
    Poly6,
    /// [`Viscosity`](super::Viscosity): its W is singular at r = 0, so it
    /// serves only the viscosity (Laplacian) role.
    Viscosity,
    /// [`CubicSpline`](super::CubicSpline).
    CubicSpline,
    /// [`WendlandC2`](super::WendlandC2).
    WendlandC2,
}

/// The floating-point operations of one evaluation of a kernel's
/// functions as written in their source (each `+ - * /`, square root and
/// library function one; the support test's `q = r / h` included;
/// comparisons none; a function with two branches, their mean): what the
/// CPU's stage work models count per pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelFlops {
    /// `W(r)`.
    pub w: f64,
    /// `(1 / r) dW/dr`, the gradient's factor.
    pub grad: f64,
    /// The Laplacian (0 for a kernel without one).
    pub laplacian: f64,
}

impl KernelKind {
    /// Every kernel, in a fixed order.
    pub const ALL: [KernelKind; 5] = [
        KernelKind::Spiky,
        KernelKind::Poly6,
        KernelKind::Viscosity,
        KernelKind::CubicSpline,
        KernelKind::WendlandC2,
    ];

    /// The operations of its functions ([`KernelFlops`]), counted from
    /// their source files.
    #[must_use]
    pub const fn flops(self) -> KernelFlops {
        let (w, grad, laplacian) = match self {
            // a = 1 - q; W = s a^3; dW/dr = -3 s a^2; grad = dW/dr / r.
            KernelKind::Spiky => (5.0, 6.0, 0.0),
            // a = 1 - q^2; W = s a^3; grad = -6 l a^2; Laplacian
            // l (-6 D a^2 + 24 q^2 a).
            KernelKind::Poly6 => (6.0, 6.0, 11.0),
            // The 2D W: a polynomial in q with ln q; its Laplacian l c (1 - q).
            KernelKind::Viscosity => (13.0, 10.0, 4.0),
            // Two branches each (q <= 1/2 and beyond), averaged.
            KernelKind::CubicSpline => (7.0, 6.0, 9.0),
            // a = 1 - q; W = s a^4 (1 + 4 q); grad = -20 l a^3.
            KernelKind::WendlandC2 => (8.0, 6.0, 13.0),
        };
        KernelFlops { w, grad, laplacian }
    }

    /// The scene-file spelling.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            KernelKind::Spiky => "spiky",
            KernelKind::Poly6 => "poly6",
            KernelKind::Viscosity => "viscosity",
            KernelKind::CubicSpline => "cubic-spline",
            KernelKind::WendlandC2 => "wendland-c2",
        }
    }

    /// Whether W is finite at r = 0, as a density kernel's self-contribution
    /// needs.
    #[must_use]
    pub const fn has_finite_centre(self) -> bool {
        !matches!(self, KernelKind::Viscosity)
    }

    /// Whether the kernel has a Laplacian defined on its whole support.
    #[must_use]
    pub const fn has_laplacian(self) -> bool {
        !matches!(self, KernelKind::Spiky)
    }
}

impl fmt::Display for KernelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
