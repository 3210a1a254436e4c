//! The simulation box, and the one place a pair's displacement is formed.

use crate::{ParameterError, Real};
use nalgebra::SVector;

/// The region particles live in: a box `[lower, upper]` with a periodic
/// flag per axis.
///
/// Every pair displacement of every backend comes from
/// [`displacement`](Self::displacement) (on the GPU, from the WGSL function
/// of the same name in `shaders/domain.wgsl`): with a periodic axis it is
/// the minimum image across the wrap, without one it is `x_i - x_j`
/// exactly. A scene asks for one with `[domain]`
/// ([`crate::scene::DomainSpec`]); without it solvers get
/// [`Domain::open`]. Every backend wraps its neighbour search and its
/// positions ([`wrap`](Self::wrap); on the GPU `wrap` in the same WGSL
/// file).
///
/// # Example
/// ```
/// use nalgebra::Vector2;
/// use sph_core::Domain;
/// let open = Domain::<f64, 2>::open();
/// let (a, b) = (Vector2::new(0.9, 0.5), Vector2::new(0.1, 0.5));
/// assert_eq!(open.displacement(&a, &b), a - b);
/// let channel = Domain::new(Vector2::new(0.0, 0.0), Vector2::new(1.0, 1.0), [true, false]).unwrap();
/// let r = channel.displacement(&a, &b);
/// assert!((r.x + 0.2).abs() < 1e-12, "across the wrap: {r}");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain<T, const D: usize> {
    lower: SVector<T, D>,
    upper: SVector<T, D>,
    periodic: [bool; D],
    /// `upper - lower` on periodic axes, 0 on the others.
    period: SVector<T, D>,
    any_periodic: bool,
}

impl<T: Real, const D: usize> Domain<T, D> {
    /// All of space, no axis periodic: displacements are `x_i - x_j`.
    #[must_use]
    pub fn open() -> Self {
        crate::constants::assert_dimension::<D>();
        let inf = T::of(f64::INFINITY);
        Self {
            lower: SVector::repeat(-inf),
            upper: SVector::repeat(inf),
            periodic: [false; D],
            period: SVector::zeros(),
            any_periodic: false,
        }
    }

    /// The box `[lower, upper]` with the given periodic axes; an error where
    /// a periodic axis has no finite, positive length.
    pub fn new(
        lower: SVector<T, D>,
        upper: SVector<T, D>,
        periodic: [bool; D],
    ) -> Result<Self, ParameterError> {
        crate::constants::assert_dimension::<D>();
        let mut period = SVector::zeros();
        for k in 0..D {
            let length = (upper[k] - lower[k]).as_f64();
            let ordered = matches!(
                lower[k].partial_cmp(&upper[k]),
                Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
            );
            if !ordered {
                return Err(ParameterError::plain(
                    &format!("domain.upper[{k}]"),
                    &format!(
                        "must be >= domain.lower[{k}] ({}), got {}",
                        lower[k].as_f64(),
                        upper[k].as_f64()
                    ),
                ));
            }
            if periodic[k] {
                if !(length.is_finite() && length > 0.0) {
                    return Err(ParameterError::new(
                        &format!("domain.periodic[{k}]"),
                        "a periodic axis needs a finite length > 0",
                        length,
                    ));
                }
                period[k] = upper[k] - lower[k];
            }
        }
        Ok(Self {
            lower,
            upper,
            periodic,
            period,
            any_periodic: periodic.iter().any(|&p| p),
        })
    }

    /// The lower corner (`-inf` on open axes of [`open`](Self::open)).
    #[must_use]
    pub fn lower(&self) -> &SVector<T, D> {
        &self.lower
    }

    /// The upper corner.
    #[must_use]
    pub fn upper(&self) -> &SVector<T, D> {
        &self.upper
    }

    /// Which axes wrap.
    #[must_use]
    pub fn periodic(&self) -> [bool; D] {
        self.periodic
    }

    /// Whether any axis wraps.
    #[must_use]
    pub fn is_periodic(&self) -> bool {
        self.any_periodic
    }

    /// The neighbour grid's cells along each periodic axis, as every
    /// backend counts them: `floor(L / h)` (at least one) cells of side `L
    /// / n` from the lower face, given as `(n, n / L)`; `None` on an open
    /// axis, where cells have side `h`.
    #[must_use]
    pub fn periodic_cells(&self, h: T) -> [Option<(i64, T)>; D] {
        std::array::from_fn(|k| {
            self.periodic[k].then(|| {
                let l = self.upper[k] - self.lower[k];
                let n = (l / h).floor().as_f64().max(1.0);
                (n as i64, T::of(n) / l)
            })
        })
    }

    /// `x_i - x_j`, through the wrap on periodic axes (the minimum image:
    /// each periodic component in `[-L/2, L/2]`). Without periodic axes it
    /// is [`open_displacement`](Self::open_displacement), bit for bit.
    #[inline(always)]
    #[must_use]
    pub fn displacement(&self, xi: &SVector<T, D>, xj: &SVector<T, D>) -> SVector<T, D> {
        let mut r = Self::open_displacement(xi, xj);
        if self.any_periodic {
            for k in 0..D {
                r[k] = self.component(k, r[k]);
            }
        }
        r
    }

    /// Axis `k`'s component of a displacement, `c = x_i[k] - x_j[k]`,
    /// through the wrap where that axis is periodic (the minimum image) and
    /// `c` itself where it is open: [`displacement`](Self::displacement)
    /// one axis at a time, bit for bit, for loops that hold coordinates
    /// axis by axis.
    #[inline(always)]
    #[must_use]
    pub fn component(&self, k: usize, c: T) -> T {
        if self.periodic[k] {
            Self::minimum_image(c, self.period[k])
        } else {
            c
        }
    }

    /// `c - l round(c / l)`, bit for bit, without the call to `round`
    /// where the turns are `0` or `±1` (`|c| < 1.5 l`: every pair of
    /// points inside the box): there `l round(c / l)` is
    /// `±0` or `±l` exactly, and `c - (±0)` is `c + 0` (which also turns
    /// `-0` into `+0`, as the product form does). `round` is a library
    /// call on x86-64's baseline instructions, and this runs per pair.
    #[inline(always)]
    fn minimum_image(c: T, l: T) -> T {
        let q = c / l;
        let turns = q.abs();
        if turns < T::of(0.5) {
            c + T::zero()
        } else if turns < T::of(1.5) {
            if q > T::zero() { c - l } else { c + l }
        } else {
            c - l * q.round()
        }
    }

    /// `x` brought into `[lower, upper)` on periodic axes (a particle that
    /// left through one face comes back through the opposite one); other
    /// axes unchanged. The identity, bit for bit, on a point already
    /// inside.
    ///
    /// ```
    /// use nalgebra::Vector2;
    /// use sph_core::Domain;
    /// let channel = Domain::new(Vector2::new(0.0, 0.0), Vector2::new(1.0, 1.0), [true, false]).unwrap();
    /// let w: Vector2<f64> = channel.wrap(&Vector2::new(1.25, -0.5));
    /// assert!((w.x - 0.25).abs() < 1e-12 && w.y == -0.5, "{w}");
    /// assert_eq!(channel.wrap(&Vector2::new(0.5, 0.5)), Vector2::new(0.5, 0.5));
    /// ```
    #[inline]
    #[must_use]
    pub fn wrap(&self, x: &SVector<T, D>) -> SVector<T, D> {
        let mut w = *x;
        if self.any_periodic {
            for k in 0..D {
                if self.periodic[k] {
                    let (lo, l) = (self.lower[k], self.period[k]);
                    if w[k] < lo || w[k] >= lo + l {
                        let turns = ((w[k] - lo) / l).floor();
                        w[k] -= l * turns;
                        // Rounding can land a point just below lower on
                        // exactly upper.
                        if w[k] >= lo + l {
                            w[k] = lo;
                        }
                    }
                }
            }
        }
        w
    }

    /// `x_i - x_j` where no axis wraps: what [`displacement`](Self::displacement)
    /// gives on a domain that is not [periodic](Self::is_periodic), for
    /// loops that ask once per particle rather than once per pair.
    #[inline(always)]
    #[must_use]
    pub fn open_displacement(xi: &SVector<T, D>, xj: &SVector<T, D>) -> SVector<T, D> {
        xi - xj
    }
}

/// How a pair loop forms its displacements, chosen once per loop rather
/// than once per pair: [`OpenAxes`] where no axis wraps (the plain
/// difference), the `&Domain` otherwise ([`Domain::displacement`]). Loops
/// generic over it are compiled once for each, so that the open case, the
/// one scenes run today, tests no axis per pair.
pub trait Displace<T, const D: usize>: Copy + Send + Sync {
    /// `x_i - x_j`.
    fn displacement(&self, xi: &SVector<T, D>, xj: &SVector<T, D>) -> SVector<T, D>;
}

/// A domain known to have no periodic axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpenAxes;

impl<T: Real, const D: usize> Displace<T, D> for OpenAxes {
    #[inline(always)]
    fn displacement(&self, xi: &SVector<T, D>, xj: &SVector<T, D>) -> SVector<T, D> {
        Domain::open_displacement(xi, xj)
    }
}

impl<T: Real, const D: usize> Displace<T, D> for &Domain<T, D> {
    #[inline(always)]
    fn displacement(&self, xi: &SVector<T, D>, xj: &SVector<T, D>) -> SVector<T, D> {
        Domain::displacement(self, xi, xj)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn open_domain_is_the_plain_difference_bitwise() {
        let d = Domain::<f32, 3>::open();
        let (a, b) = (
            Vector3::new(0.1f32, -2.5, 7.0),
            Vector3::new(1e-8f32, 3.0, -7.0),
        );
        let r = d.displacement(&a, &b);
        let want = a - b;
        for k in 0..3 {
            assert_eq!(r[k].to_bits(), want[k].to_bits());
        }
    }

    /// Contract: the minimum image's fast path is the product form `c - l
    /// round(c / l)` bit for bit, in both precisions, for every
    /// difference: zeros of either sign, the half and one-and-a-half
    /// turns and the values next to them, far turns, and not-a-number.
    #[test]
    fn minimum_image_is_the_product_form_bitwise() {
        fn check<T: Real>(l: T, next: impl Fn(T, bool) -> T) {
            let mut cs = vec![T::zero(), -T::zero(), T::of(f64::NAN)];
            for turns in [0.5, 1.5, 2.5, 1.0, 0.25, 3.0, 1e6] {
                let c = l * T::of(turns);
                for v in [c, -c] {
                    cs.extend([v, next(v, true), next(v, false)]);
                }
            }
            for k in 0..2000 {
                cs.push(l * T::of((k as f64 - 1000.0) * 1.7e-3));
            }
            for c in cs {
                let want = c - l * (c / l).round();
                let got = Domain::<T, 2>::minimum_image(c, l);
                assert!(
                    got.as_f64().to_bits() == want.as_f64().to_bits()
                        || (got.as_f64().is_nan() && want.as_f64().is_nan()),
                    "c = {c:?}, l = {l:?}: {got:?} against {want:?}"
                );
            }
        }
        check(0.37f32, |v: f32, up| {
            f32::from_bits(if up { v.to_bits() + 1 } else { v.to_bits() - 1 })
        });
        check(0.37f64, |v: f64, up| {
            f64::from_bits(if up { v.to_bits() + 1 } else { v.to_bits() - 1 })
        });
    }

    #[test]
    fn open_axes_displace_as_an_open_domain() {
        let (a, b) = (Vector3::new(0.3f64, 1.0, -2.0), Vector3::new(0.1, 0.7, 5.0));
        let open = Domain::<f64, 3>::open();
        let via_domain = Displace::displacement(&&open, &a, &b);
        assert_eq!(OpenAxes.displacement(&a, &b), via_domain);
    }

    #[test]
    fn periodic_axis_gives_the_minimum_image() {
        let lo = Vector3::new(0.0f64, 0.0, 0.0);
        let hi = Vector3::new(2.0, 1.0, 1.0);
        let d = Domain::new(lo, hi, [true, false, true]).unwrap();
        let r = d.displacement(&Vector3::new(1.9, 0.9, 0.05), &Vector3::new(0.1, 0.1, 0.95));
        assert!((r.x + 0.2).abs() < 1e-12, "{r}");
        assert!(
            (r.y - 0.8).abs() < 1e-12,
            "the open axis does not wrap: {r}"
        );
        assert!((r.z - 0.1).abs() < 1e-12, "{r}");
        // Antisymmetric, as every pair term needs.
        let back = d.displacement(&Vector3::new(0.1, 0.1, 0.95), &Vector3::new(1.9, 0.9, 0.05));
        assert!((r + back).norm() < 1e-12);
    }

    #[test]
    fn a_periodic_axis_needs_a_length() {
        let lo = Vector3::new(0.0f64, 0.0, 0.0);
        let inf = Vector3::new(f64::INFINITY, 1.0, 1.0);
        assert!(Domain::new(lo, inf, [true, false, false]).is_err());
        assert!(Domain::new(lo, lo, [false, true, false]).is_err());
        assert!(Domain::new(lo, inf, [false, true, false]).is_ok());
        assert!(Domain::new(inf, lo, [false; 3]).is_err());
    }
}
