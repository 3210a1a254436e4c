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

impl KernelKind {
    /// Every kernel, in a fixed order.
    pub const ALL: [KernelKind; 5] = [
        KernelKind::Spiky,
        KernelKind::Poly6,
        KernelKind::Viscosity,
        KernelKind::CubicSpline,
        KernelKind::WendlandC2,
    ];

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
