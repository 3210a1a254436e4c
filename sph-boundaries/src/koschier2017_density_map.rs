//! The density-map boundary of Koschier & Bender (2017).

use nalgebra::SVector;
use sph_core::kernels::{AnyKernel, Kernel, KernelKind};
use sph_core::model::{WallKind, WallsModel};
use sph_core::scene::{PressureForm, Scene};
use sph_core::{ParameterError, Real};

/// Wall density and pressure force after Koschier & Bender (2017), "Density
/// maps for improved SPH boundary handling" (SCA '17), in the planar-wall
/// approximation.
///
/// A particle at distance `phi` from a wall sees the solid as the half-space
/// beyond a plane at that distance. The solid's share of the kernel integral,
///
/// `Gamma(phi) = int_{solid} W(|x - y|) dy`,
///
/// depends on `phi / h` only; it is tabulated once per kernel and h, on
/// `resolution` intervals of `[0, h]` (with `Gamma(-phi) = 1 - Gamma(phi)`
/// for particles that have entered the wall, and 0 beyond h). The solid acts
/// as rest-density fluid: it adds `rho0 Gamma(phi)` to the density, so the
/// density of a particle at a wall is right without boundary particles, and
/// it exerts a pressure force whose gradient term is
/// `grad (rho0 Gamma) = rho0 Gamma'(phi) grad phi`, with the particle's own
/// pressure mirrored into the wall (clamped at 0: a wall pushes, it never
/// pulls).
///
/// Between samples, Gamma is interpolated by cubic Hermite (with the exact
/// derivative at the samples) and Gamma' linearly.
#[derive(Clone, Debug, PartialEq)]
pub struct DensityMap<T, const D: usize> {
    h: T,
    inv_h: T,
    rest_density: T,
    intervals: usize,
    /// Gamma at s_k = k / intervals, k = 0..=intervals.
    gamma: Vec<T>,
    /// -dGamma/ds at s_k (s = phi / h), which is >= 0.
    slope: Vec<T>,
    /// Hydrostatic moments at s_k: normal and tangential
    /// (see [`hydrostatic_moments`](Self::hydrostatic_moments)).
    moment_n: Vec<T>,
    moment_t: Vec<T>,
}

impl<T: Real, const D: usize> DensityMap<T, D> {
    /// Tabulates the map for `kernel` (evaluated in `f64`; its support is h)
    /// on `resolution >= 16` intervals, for rest density `rest_density`.
    ///
    /// # Example
    /// ```
    /// use sph_boundaries::DensityMap;
    /// use sph_core::kernels::CubicSpline;
    /// let k = CubicSpline::<f64, 2>::new(0.1).unwrap();
    /// let map = DensityMap::<f64, 2>::new(&k, 1000.0, 1024).unwrap();
    /// assert!((map.volume_fraction(0.0) - 0.5).abs() < 1e-9); // on the wall: half the kernel is solid
    /// assert_eq!(map.volume_fraction(0.1), 0.0);              // one h away: none
    /// ```
    pub fn new<K: Kernel<f64, D>>(
        kernel: &K,
        rest_density: f64,
        resolution: usize,
    ) -> Result<Self, ParameterError> {
        check(resolution, rest_density)?;
        let h = kernel.support();
        let n = resolution;
        let plane = |t: f64| plane_integral::<K, D>(kernel, t);
        let mut slope = vec![0.0f64; n + 1];
        let mut gamma = vec![0.0f64; n + 1];
        for k in (0..n).rev() {
            let (a, b) = (k as f64 / n as f64 * h, (k + 1) as f64 / n as f64 * h);
            gamma[k] = gamma[k + 1] + gauss(&plane, a, b, &GL4);
        }
        for (k, s) in slope.iter_mut().enumerate() {
            // -dGamma/ds = h * A(s h).
            *s = h * plane(k as f64 / n as f64 * h);
        }
        let (moment_n, moment_t): (Vec<f64>, Vec<f64>) = (0..=n)
            .map(|k| moments::<K, D>(kernel, k as f64 / n as f64 * h))
            .unzip();
        Ok(Self::from_tables(
            h,
            rest_density,
            [gamma, slope, moment_n, moment_t],
        ))
    }

    /// The map of a solid made of sheets at `(k + 1/2) spacing` beyond the
    /// wall (k = 0, 1, ...), each of density `rest_density` over a
    /// thickness `spacing` and continuous along the wall
    /// ([`WallLayers::FluidSpacing`](sph_core::scene::WallLayers)): the
    /// mirror image of fluid layers at half a spacing, one and a half, ...
    /// from the wall, so that such a lattice at rest sums to the bulk's
    /// density and is balanced layer by layer. As `spacing` goes to zero it
    /// becomes [`new`](Self::new)'s continuum (the midpoint rule of the
    /// same integrals).
    ///
    /// # Example
    /// ```
    /// use sph_boundaries::DensityMap;
    /// use sph_core::kernels::WendlandC2;
    /// let k = WendlandC2::<f64, 2>::new(0.04).unwrap();
    /// let continuum = DensityMap::<f64, 2>::new(&k, 1000.0, 256).unwrap();
    /// let layered = DensityMap::<f64, 2>::layered(&k, 1000.0, 256, 0.01).unwrap();
    /// // Half a spacing from the floor the two differ by the midpoint rule's error.
    /// let (c, l) = (continuum.volume_fraction(0.005), layered.volume_fraction(0.005));
    /// assert!((c - l).abs() > 1e-3 && (c - l).abs() < 2e-2);
    /// ```
    pub fn layered<K: Kernel<f64, D>>(
        kernel: &K,
        rest_density: f64,
        resolution: usize,
        spacing: f64,
    ) -> Result<Self, ParameterError> {
        check(resolution, rest_density)?;
        let h = kernel.support();
        if !(spacing.is_finite() && spacing >= h / 4096.0) {
            return Err(ParameterError::new(
                "spacing",
                "must be finite and at least h / 4096",
                spacing,
            ));
        }
        let n = resolution;
        // Entry k sums the sheets closer than h: t = phi + (l + 1/2) spacing.
        let entry = |k: usize| -> [f64; 4] {
            let phi = k as f64 / n as f64 * h;
            let mut sums = [0.0; 4];
            for l in 0.. {
                let t = phi + (f64::from(l) + 0.5) * spacing;
                if t >= h {
                    break;
                }
                let (mn, mt) = plane_moments::<K, D>(kernel, t);
                sums[0] += spacing * plane_integral::<K, D>(kernel, t);
                // -dGamma/ds = -h sum spacing dP/dt.
                sums[1] -= h * spacing * plane_integral_derivative::<K, D>(kernel, t);
                sums[2] += spacing * mn;
                sums[3] += spacing * mt;
            }
            sums
        };
        let entries: Vec<[f64; 4]> = (0..=n).map(entry).collect();
        let tables = [0, 1, 2, 3].map(|c| entries.iter().map(|e| e[c]).collect());
        Ok(Self::from_tables(h, rest_density, tables))
    }

    /// The map of a scene whose walls are a density map of `resolution`
    /// samples: its density kernel, rest density and layers
    /// ([`Scene::wall_layer_spacing`]).
    pub fn for_scene(scene: &Scene, resolution: usize) -> Result<Self, ParameterError> {
        let ph = &scene.physics;
        Self::for_kernel(
            ph.kernels.density,
            ph.smoothing_length,
            ph.rest_density,
            resolution,
            scene.wall_layer_spacing(),
        )
    }

    /// The map of a resolved model's walls; `None` for another boundary
    /// model.
    pub fn for_walls(walls: &WallsModel<D>) -> Result<Option<Self>, ParameterError> {
        match walls.kind {
            WallKind::DensityMap {
                resolution,
                kernel,
                h,
                rest_density,
                layer_spacing,
            } => Self::for_kernel(kernel, h, rest_density, resolution, layer_spacing).map(Some),
            _ => Ok(None),
        }
    }

    /// The map of density kernel `kind` with support `h`: continuum, or
    /// layered at `layer_spacing`.
    fn for_kernel(
        kind: KernelKind,
        h: f64,
        rest_density: f64,
        resolution: usize,
        layer_spacing: Option<f64>,
    ) -> Result<Self, ParameterError> {
        let kernel = AnyKernel::<f64, D>::new(kind, h)?;
        match layer_spacing {
            Some(spacing) => Self::layered(&kernel, rest_density, resolution, spacing),
            None => Self::new(&kernel, rest_density, resolution),
        }
    }

    /// The map from its tables (Gamma, -dGamma/ds, normal and tangential
    /// moments at `s_k = k / intervals`), all in `f64`.
    fn from_tables(h: f64, rest_density: f64, tables: [Vec<f64>; 4]) -> Self {
        let [gamma, slope, moment_n, moment_t] = tables;
        Self {
            h: T::of(h),
            inv_h: T::of(1.0 / h),
            rest_density: T::of(rest_density),
            intervals: gamma.len() - 1,
            gamma: gamma.into_iter().map(T::of).collect(),
            slope: slope.into_iter().map(T::of).collect(),
            moment_n: moment_n.into_iter().map(T::of).collect(),
            moment_t: moment_t.into_iter().map(T::of).collect(),
        }
    }

    /// Sample `k` of the table (`k <= resolution`): `Gamma(k / resolution)`
    /// and `-dGamma/ds` there (s = phi / h), for backends that interpolate
    /// the same table themselves (the GPU).
    #[must_use]
    pub fn table_entry(&self, k: usize) -> (T, T) {
        (
            self.gamma[k.min(self.intervals)],
            self.slope[k.min(self.intervals)],
        )
    }

    /// Sample `k` of the hydrostatic moments (normal, tangential), for
    /// backends that interpolate the table themselves.
    #[must_use]
    pub fn moment_entry(&self, k: usize) -> (T, T) {
        (
            self.moment_n[k.min(self.intervals)],
            self.moment_t[k.min(self.intervals)],
        )
    }

    /// The hydrostatic moments of the solid at distance `phi`,
    ///
    /// `A_n = int_solid (r.n)^2 W'(|r|)/|r| dr`, `A_t = int_solid (r.t)^2 W'(|r|)/|r| dr`
    ///
    /// (r from a solid point to the particle, n the wall normal, t a unit
    /// tangent): 0 beyond h, -1/2 on the wall, -1 deep inside (linear
    /// interpolation of the table; `A(-phi) = -1 - A(phi)`).
    #[inline]
    pub fn hydrostatic_moments(&self, phi: T) -> (T, T) {
        let s = phi * self.inv_h;
        if s >= T::one() {
            return (T::zero(), T::zero());
        }
        if s <= -T::one() {
            return (-T::one(), -T::one());
        }
        let (k, u) = self.locate(s.abs());
        let lerp = |t: &[T]| t[k] * (T::one() - u) + t[k + 1] * u;
        let (an, at) = (lerp(&self.moment_n), lerp(&self.moment_t));
        if s >= T::zero() {
            (an, at)
        } else {
            (-T::one() - an, -T::one() - at)
        }
    }

    /// The acceleration the wall adds when its fluid is taken at the
    /// particle's pressure plus the hydrostatic pressure of gravity `g`
    /// across it, `p_w(y) = p_i + rho0 g.(y - x_i)` (Adami, Hu & Adams 2012,
    /// "A generalized wall boundary condition for smoothed particle
    /// hydrodynamics", J. Comput. Phys. 231, eq. 27, carried to the
    /// density map's continuum wall): `J = g_n A_n n + A_t g_t` for the
    /// symmetric form (times `rho0 / (2 rho)` for the seed form), returned
    /// as its normal and tangential parts. The normal part acts only where
    /// gravity points into the wall (a ceiling does not pull). Without it,
    /// fluid beside a wall lacks the half of its buoyancy that the missing
    /// neighbours would give and sinks along the wall, and a floor carries
    /// the column's weight only with a pressure excess of order rho0 g h.
    #[inline]
    pub fn hydrostatic_acceleration(
        &self,
        phi: T,
        normal: &SVector<T, D>,
        gravity: &SVector<T, D>,
    ) -> (SVector<T, D>, SVector<T, D>) {
        let (an, at) = self.hydrostatic_moments(phi);
        let gn = gravity.dot(normal);
        let gt = gravity - normal * gn;
        (normal * (gn.min(T::zero()) * an), gt * at)
    }

    /// The table's intervals of `[0, h]` (its samples number one more).
    #[must_use]
    pub fn intervals(&self) -> usize {
        self.intervals
    }

    /// The support h: the wall does nothing for `phi >= h`.
    pub fn range(&self) -> T {
        self.h
    }

    /// Table position of `s in [0, 1)`: interval index and fraction.
    #[inline]
    fn locate(&self, s: T) -> (usize, T) {
        let x = s * T::of(self.intervals as f64);
        let k = x.floor();
        let idx = (k.as_f64() as usize).min(self.intervals - 1);
        (idx, x - T::of(idx as f64))
    }

    /// `Gamma(s)` for `s = phi / h in [0, 1)`.
    #[inline]
    fn gamma_positive(&self, s: T) -> T {
        let (k, u) = self.locate(s);
        let ds = T::one() / T::of(self.intervals as f64);
        let (u2, u3) = (u * u, u * u * u);
        let two = T::of(2.0);
        let three = T::of(3.0);
        let h00 = two * u3 - three * u2 + T::one();
        let h10 = u3 - two * u2 + u;
        let h01 = -two * u3 + three * u2;
        let h11 = u3 - u2;
        h00 * self.gamma[k] - h10 * ds * self.slope[k] + h01 * self.gamma[k + 1]
            - h11 * ds * self.slope[k + 1]
    }

    /// The solid's share of the kernel integral at wall distance `phi`:
    /// 0 for `phi >= h`, 1/2 on the wall, 1 for `phi <= -h`.
    #[inline]
    pub fn volume_fraction(&self, phi: T) -> T {
        let s = phi * self.inv_h;
        if s >= T::one() {
            T::zero()
        } else if s <= -T::one() {
            T::one()
        } else if s >= T::zero() {
            self.gamma_positive(s)
        } else {
            T::one() - self.gamma_positive(-s)
        }
    }

    /// `d Gamma / d phi` (<= 0: the share shrinks away from the wall).
    #[inline]
    pub fn volume_fraction_derivative(&self, phi: T) -> T {
        let s = (phi * self.inv_h).abs();
        if s >= T::one() {
            return T::zero();
        }
        let (k, u) = self.locate(s);
        -(self.slope[k] * (T::one() - u) + self.slope[k + 1] * u) * self.inv_h
    }

    /// The wall's contribution to a particle's density, `rho0 Gamma(phi)`.
    #[inline]
    pub fn density(&self, phi: T) -> T {
        self.rest_density * self.volume_fraction(phi)
    }

    /// Gradient of the wall's density contribution with respect to the
    /// particle's position, `rho0 Gamma'(phi) grad phi`.
    #[inline]
    pub fn density_gradient(&self, phi: T, grad: &SVector<T, D>) -> SVector<T, D> {
        grad * (self.rest_density * self.volume_fraction_derivative(phi))
    }

    /// The wall's pressure acceleration on a particle with pressure `p` and
    /// density `rho`, the continuum limit of the fluid's pressure sum with the
    /// wall as rest-density fluid at pressure `max(p, 0)`:
    /// symmetric `-(p/rho^2 + p/rho0^2) grad(rho0 Gamma)`,
    /// seed `-(p / rho) Gamma'(phi) grad phi`.
    #[inline]
    pub fn pressure_acceleration(
        &self,
        phi: T,
        grad: &SVector<T, D>,
        p: T,
        rho: T,
        form: PressureForm,
    ) -> SVector<T, D> {
        self.share_pressure_acceleration(
            &(grad * self.volume_fraction_derivative(phi)),
            p,
            rho,
            form,
        )
    }

    /// As [`pressure_acceleration`](Self::pressure_acceleration), from the
    /// gradient of the solid's share of the kernel, `grad Gamma` (for
    /// several walls: [`wall_terms`](crate::wall_terms)).
    #[inline]
    pub fn share_pressure_acceleration(
        &self,
        share_grad: &SVector<T, D>,
        p: T,
        rho: T,
        form: PressureForm,
    ) -> SVector<T, D> {
        let pw = p.max(T::zero());
        let factor = match form {
            PressureForm::Symmetric => {
                (pw / (rho * rho) + pw / (self.rest_density * self.rest_density))
                    * self.rest_density
            }
            PressureForm::Seed => pw / rho,
        };
        share_grad * (-factor)
    }

    /// Rest density rho0.
    pub fn rest_density(&self) -> T {
        self.rest_density
    }
}

/// 4-point Gauss-Legendre nodes and weights on [-1, 1].
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// 16-point Gauss-Legendre on [-1, 1] (half the nodes; symmetric).
const GL16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

fn gauss(f: &impl Fn(f64) -> f64, a: f64, b: f64, rule: &[(f64, f64)]) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    half * rule.iter().map(|(x, w)| w * f(mid + half * x)).sum::<f64>()
}

fn gauss16(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    half * GL16
        .iter()
        .map(|(x, w)| w * (f(mid + half * x) + f(mid - half * x)))
        .sum::<f64>()
}

/// `int f` over `[a, b]` in `pieces` pieces of 16-point Gauss-Legendre, with
/// an extra break at `kink` if it lies inside (the cubic spline's q = 1/2).
pub(crate) fn integrate(f: &impl Fn(f64) -> f64, a: f64, b: f64, kink: f64, pieces: usize) -> f64 {
    if a >= b {
        return 0.0;
    }
    let segments: &[(f64, f64)] = &if kink > a && kink < b {
        vec![(a, kink), (kink, b)]
    } else {
        vec![(a, b)]
    };
    segments
        .iter()
        .map(|&(lo, hi)| {
            let len = (hi - lo) / pieces as f64;
            (0..pieces)
                .map(|p| gauss16(f, lo + p as f64 * len, lo + (p + 1) as f64 * len))
                .sum::<f64>()
        })
        .sum()
}

/// The hydrostatic moments (normal, tangential) of the half-space beyond a
/// plane at distance `t >= 0`: `int_t^h W'(r) r^D a(t / r) dr` with the
/// angular integrals of `cos^2` and of one tangent's `sin^2` over the cap
/// `cos theta > t / r`, in closed form.
fn moments<K: Kernel<f64, D>, const D: usize>(kernel: &K, t: f64) -> (f64, f64) {
    let h = kernel.support();
    if t >= h {
        return (0.0, 0.0);
    }
    let angular = |c: f64| -> (f64, f64) {
        let c = c.clamp(-1.0, 1.0);
        if D == 3 {
            let n = 2.0 * std::f64::consts::PI * (1.0 - c * c * c) / 3.0;
            let t = std::f64::consts::PI * ((1.0 - c) - (1.0 - c * c * c) / 3.0);
            (n, t)
        } else {
            let a = c.acos();
            let sc = c * (1.0 - c * c).sqrt();
            (a + sc, a - sc)
        }
    };
    let radial = |r: f64, pick: fn((f64, f64)) -> f64| {
        kernel.dw_dr(r) * r.powi(D as i32) * pick(angular(t / r))
    };
    let n = integrate(&|r| radial(r, |a| a.0), t, h, 0.5 * h, 8);
    let tt = integrate(&|r| radial(r, |a| a.1), t, h, 0.5 * h, 8);
    (n, tt)
}

/// Integral of W over the plane (line in 2D) at distance `t` from the
/// particle: 3D `int_t^h W(r) 2 pi r dr`; 2D `2 int_0^sqrt(h^2-t^2)
/// W(sqrt(t^2 + x^2)) dx`.
fn plane_integral<K: Kernel<f64, D>, const D: usize>(kernel: &K, t: f64) -> f64 {
    let h = kernel.support();
    if t >= h {
        return 0.0;
    }
    if D == 3 {
        let f = |r: f64| kernel.w(r) * 2.0 * std::f64::consts::PI * r;
        integrate(&f, t, h, 0.5 * h, 2)
    } else {
        line_integral(h, t, |_, r| kernel.w(r))
    }
}

/// 2D: `2 int_0^sqrt(h^2-t^2) f(x, r) dx` along the line at distance `t < h`
/// from the particle, `r = sqrt(t^2 + x^2)` (split where r = h/2, the
/// kernels' kink).
pub(crate) fn line_integral(h: f64, t: f64, f: impl Fn(f64, f64) -> f64) -> f64 {
    let end = (h * h - t * t).sqrt();
    let kink = (0.25 * h * h - t * t).max(0.0).sqrt();
    2.0 * integrate(&|x| f(x, (t * t + x * x).sqrt()), 0.0, end, kink, 4)
}

/// The table's resolution and the rest density, checked.
fn check(resolution: usize, rest_density: f64) -> Result<(), ParameterError> {
    if !(16..=1 << 20).contains(&resolution) {
        return Err(ParameterError::new(
            "resolution",
            "must be in [16, 1048576]",
            resolution as f64,
        ));
    }
    if !(rest_density.is_finite() && rest_density > 0.0) {
        return Err(ParameterError::new(
            "rest_density",
            "must be finite and > 0",
            rest_density,
        ));
    }
    Ok(())
}

/// `d/dt` of [`plane_integral`]: 3D `-2 pi t W(t)`; 2D `2 int_0^sqrt(h^2-t^2)
/// W'(r) t / r dx`, `r = sqrt(t^2 + x^2)` (W vanishes at the end).
fn plane_integral_derivative<K: Kernel<f64, D>, const D: usize>(kernel: &K, t: f64) -> f64 {
    let h = kernel.support();
    if t >= h {
        return 0.0;
    }
    if D == 3 {
        -2.0 * std::f64::consts::PI * t * kernel.w(t)
    } else {
        line_integral(h, t, |_, r| kernel.dw_dr(r) * t / r)
    }
}

/// The hydrostatic moments (normal, tangential) of the plane at distance
/// `t`, per unit thickness: `int_plane (r.n)^2 W'(|r|)/|r| dA` and the
/// same with one tangent, whose integrals over `t` from `phi` to h are
/// [`moments`]. 3D (`dA = 2 pi rho d rho = 2 pi r dr`): `-2 pi t^2 W(t)`
/// and `pi int_t^h (r^2 - t^2) W'(r) dr`; 2D: `2 int t^2 W'(r)/r dx` and
/// `2 int x^2 W'(r)/r dx`.
fn plane_moments<K: Kernel<f64, D>, const D: usize>(kernel: &K, t: f64) -> (f64, f64) {
    let h = kernel.support();
    if t >= h {
        return (0.0, 0.0);
    }
    if D == 3 {
        let tangential = integrate(
            &|r: f64| (r * r - t * t) * kernel.dw_dr(r),
            t,
            h,
            0.5 * h,
            4,
        );
        (
            -2.0 * std::f64::consts::PI * t * t * kernel.w(t),
            std::f64::consts::PI * tangential,
        )
    } else {
        (
            line_integral(h, t, |_, r| t * t * kernel.dw_dr(r) / r),
            line_integral(h, t, |x, r| x * x * kernel.dw_dr(r) / r),
        )
    }
}
