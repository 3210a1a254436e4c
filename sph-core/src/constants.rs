//! Every dimension- and precision-dependent constant, in one place.
//!
//! sph is generic over the dimension `const D: usize`; only D = 2 and D = 3
//! are meaningful. [`assert_dimension`] is the one place that enforces it, at
//! compile time: every constructor that takes a `D` calls it, so a
//! `Spiky::<f64, 4>` fails to build instead of computing nonsense.
//!
//! Kernel normalisation constants are tabulated here per dimension. Each
//! kernel is written as `W(r) = sigma_D / h^D * f(r / h)` with a dimensionless
//! shape `f` on `[0, 1]`; `sigma_D` makes the integral of W over the ball of
//! radius h equal to one. The seed program used the 3D constants in 2D; the
//! kernel tests integrate every entry below by quadrature, so a wrong entry
//! fails them.

use std::f64::consts::PI;

/// The dimension check, evaluated at compile time when referenced.
struct DimensionCheck<const D: usize>;

impl<const D: usize> DimensionCheck<D> {
    const OK: () = assert!(D == 2 || D == 3, "sph supports only D = 2 and D = 3");
}

/// Compile-time guard that `D` is 2 or 3; call it in every constructor that
/// is generic over `D`.
///
/// # Example
/// ```
/// sph_core::constants::assert_dimension::<2>();
/// ```
#[inline(always)]
pub const fn assert_dimension<const D: usize>() {
    #[allow(clippy::let_unit_value)]
    let () = DimensionCheck::<D>::OK;
}

/// Normalisation constants of one kernel shape, for 2D and 3D.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Normalisation {
    /// sigma in 2D.
    pub d2: f64,
    /// sigma in 3D.
    pub d3: f64,
}

impl Normalisation {
    /// The constant for dimension `D`.
    #[must_use]
    pub const fn for_dim<const D: usize>(&self) -> f64 {
        assert_dimension::<D>();
        if D == 2 { self.d2 } else { self.d3 }
    }
}

/// Spiky kernel (Desbrun & Gascuel 1996; Mueller et al. 2003):
/// `f(q) = (1 - q)^3`. 2D: `10 / pi`, 3D: `15 / pi`.
pub const SPIKY: Normalisation = Normalisation {
    d2: 10.0 / PI,
    d3: 15.0 / PI,
};

/// Poly6 kernel (Mueller et al. 2003): `f(q) = (1 - q^2)^3`.
/// 2D: `4 / pi`, 3D: `315 / (64 pi)`.
pub const POLY6: Normalisation = Normalisation {
    d2: 4.0 / PI,
    d3: 315.0 / (64.0 * PI),
};

/// Viscosity kernel (Mueller et al. 2003, redone in 2D).
/// 3D: `f(q) = -q^3/2 + q^2 + 1/(2q) - 1`, sigma `15 / (2 pi)`;
/// 2D: `f(q) = q^2/4 - q^3/9 - 5/36 + ln(1/q)/6`, sigma `40 / pi`.
pub const VISCOSITY: Normalisation = Normalisation {
    d2: 40.0 / PI,
    d3: 15.0 / (2.0 * PI),
};

/// Cubic B-spline (Monaghan 1992) with support h (q = r/h <= 1):
/// `f(q) = 6 (q^3 - q^2) + 1` for `q <= 1/2`, `2 (1 - q)^3` beyond.
/// 2D: `40 / (7 pi)`, 3D: `8 / pi`.
pub const CUBIC_SPLINE: Normalisation = Normalisation {
    d2: 40.0 / (7.0 * PI),
    d3: 8.0 / PI,
};

/// Wendland C2 (Wendland 1995) with support h: `f(q) = (1 - q)^4 (1 + 4 q)`.
/// 2D: `7 / pi`, 3D: `21 / (2 pi)`.
pub const WENDLAND_C2: Normalisation = Normalisation {
    d2: 7.0 / PI,
    d3: 21.0 / (2.0 * PI),
};

/// Surface measure of the unit sphere in `D` dimensions: `2 pi` (circle) or
/// `4 pi` (sphere). Used to integrate radial functions.
#[must_use]
pub const fn unit_sphere_measure<const D: usize>() -> f64 {
    assert_dimension::<D>();
    if D == 2 { 2.0 * PI } else { 4.0 * PI }
}

/// The smallest `q = r / h` at which the viscosity kernel's W and dW/dr are
/// evaluated; below it they are held at their value there.
///
/// Mueller's viscosity kernel is singular at r = 0 (`h / (2r)` in 3D,
/// `ln(h / r)` in 2D). Forces use only its Laplacian, which is finite, but W
/// and grad W must never return infinity or NaN. The floor is chosen per
/// precision so that, for every h in [1e-4, 1e4], the held values stay finite
/// (3D gradient ~ `sigma / (h^4 q^2)`) while the mass it removes from the unit
/// integral (`O(q_min^2)`) is far below round-off of the integral itself.
#[must_use]
pub fn singular_q_floor<T: crate::Real>() -> T {
    // 1e-6 for both precisions: at h = 1e-4 the 3D gradient is ~1e28, below
    // f32::MAX (3.4e38); the neglected mass is ~1e-12.
    T::of(1e-6)
}
