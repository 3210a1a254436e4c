//! The no-slip wall of Morris, Fox & Zhu (1997), carried to the density
//! map's continuum (or layered) solid.

use crate::koschier2017_density_map::{integrate, line_integral};
use nalgebra::SVector;
use sph_core::kernels::{AnyKernel, Kernel, KernelKind};
use sph_core::model::{MORRIS_ETA2, WallKind, WallsModel};
use sph_core::{ParameterError, Real};

/// The cap on the ghost velocity's extrapolation, Morris et al.'s
/// `beta_max`: a ghost `d` deep in the wall moves at `v_w - (d / phi)(v_i -
/// v_w)` with `1 + d / phi` at most this, so that particles closing on the
/// wall do not see ever faster ghosts. Morris et al. take 1.5 with a
/// support of about 2 dx. A support of 3 dx reaches ghosts 7 times as deep
/// as the first layer's `phi = dx / 2`, and 1.5 there let Poiseuille
/// flow slip by 0.35 dx (profile 3.6 to 4.4 % high). At 4 the first layer
/// sees its ghosts to 1.5 dx, and 8 changed no digit of that test.
pub const MORRIS_BETA_MAX: f64 = 4.0;

/// The walls' share of Morris et al.'s (1997) laminar viscosity, for
/// density-map walls.
///
/// Morris, Fox & Zhu (1997), "Modeling low Reynolds number incompressible
/// flows using SPH", J. Comput. Phys. 136, give the boundary particles a
/// velocity extrapolated from the fluid particle's: a boundary particle
/// `d` beyond the wall, seen from a fluid particle `phi` before it, moves
/// at `v_w - (d / phi)(v_i - v_w)`, so that the velocity's linear profile
/// continues through the wall and vanishes on it. The pair term of the
/// viscosity then carries `beta = min(beta_max, 1 + d / phi)` times
/// `(v_i - v_w)`. Taking the solid as rest-density fluid beyond a plane (the
/// density map's picture), the sum over the solid becomes
///
/// `a_i = nu (rho_i + rho0) / rho_i S(phi) (v_i - v_w)`, `v_w` the face's
/// velocity along itself (`boundary.moving`; 0 for walls at rest),
/// `S(phi) = int_solid beta (r^2 / (r^2 + eta^2)) W'(r) / r dV`,
///
/// a function of `phi / h` only (`S <= 0`: the wall drags the particle
/// towards its own velocity), tabulated once per kernel and h on
/// `resolution` intervals of `[0, h]`. Over the continuum solid (the
/// integral over the half-space) or over sheets `spacing` thick at `(k +
/// 1/2) spacing` beyond the wall (the layered solid,
/// [`DensityMap::layered`](crate::DensityMap::layered)). Several walls
/// within h add, face by face ([`wall_no_slip`](crate::wall_no_slip)).
///
/// # Example
/// ```
/// use sph_boundaries::MorrisNoSlip;
/// use sph_core::kernels::KernelKind;
/// let wall = MorrisNoSlip::<f64, 2>::new(KernelKind::WendlandC2, 0.03, 1000.0, 1e-3, 256, None).unwrap();
/// assert!(wall.share(0.005) < 0.0);        // near the wall: a drag
/// assert_eq!(wall.share(0.03), 0.0);       // one h away: none
/// assert!(wall.share(0.002) < wall.share(0.02));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct MorrisNoSlip<T, const D: usize> {
    inv_h: T,
    rest_density: T,
    nu: T,
    /// `S` at `s_k = k / intervals`, `k = 0..=intervals`.
    share: Vec<T>,
    /// The moving faces: unit normal into the fluid, velocity.
    moving: Vec<(SVector<T, D>, SVector<T, D>)>,
}

impl<T: Real, const D: usize> MorrisNoSlip<T, D> {
    /// The walls' share for the viscosity of kinematic viscosity `nu > 0`
    /// on the pressure kernel `kind` of support `h`, walls of density
    /// `rest_density`, continuum (`layer_spacing` `None`) or layered.
    pub fn new(
        kind: KernelKind,
        h: f64,
        rest_density: f64,
        nu: f64,
        resolution: usize,
        layer_spacing: Option<f64>,
    ) -> Result<Self, ParameterError> {
        if !(nu.is_finite() && nu > 0.0) {
            return Err(ParameterError::new(
                "physics.viscosity.nu",
                "must be finite and > 0",
                nu,
            ));
        }
        if !(16..=1 << 20).contains(&resolution) {
            return Err(ParameterError::new(
                "resolution",
                "must be in [16, 1048576]",
                resolution as f64,
            ));
        }
        let kernel = AnyKernel::<f64, D>::new(kind, h)?;
        let eta2 = MORRIS_ETA2 * h * h;
        let plane = |t: f64| viscous_plane::<D>(&kernel, t, eta2);
        let bmax = MORRIS_BETA_MAX;
        let beta = |t: f64, phi: f64| {
            if phi > 0.0 { (t / phi).min(bmax) } else { bmax }
        };
        let n = resolution;
        let entry = |k: usize| -> f64 {
            let phi = k as f64 / n as f64 * h;
            match layer_spacing {
                Some(spacing) => {
                    let mut sum = 0.0;
                    for l in 0.. {
                        let t = phi + (f64::from(l) + 0.5) * spacing;
                        if t >= h {
                            break;
                        }
                        sum += spacing * plane(t) * beta(t, phi);
                    }
                    sum
                }
                None => {
                    let split = (bmax * phi).min(h);
                    let near = integrate(&|t| plane(t) * beta(t, phi), phi, split, 0.5 * h, 2);
                    near + bmax * integrate(&plane, split, h, 0.5 * h, 2)
                }
            }
        };
        Ok(Self {
            inv_h: T::of(1.0 / h),
            rest_density: T::of(rest_density),
            nu: T::of(nu),
            share: (0..=n).map(|k| T::of(entry(k))).collect(),
            moving: Vec::new(),
        })
    }

    /// The same walls with the faces of normal `n` (unit, into the fluid)
    /// moving at `v` along themselves.
    #[must_use]
    pub fn with_moving(mut self, moving: &[(SVector<f64, D>, SVector<f64, D>)]) -> Self {
        self.moving = moving
            .iter()
            .map(|(n, v)| (n.map(T::of), v.map(T::of)))
            .collect();
        self
    }

    /// The velocity of the face whose normal is `n`: a moving face's where
    /// `n` is its normal (within 1e-6 in the cosine), else at rest.
    #[inline]
    pub fn wall_velocity(&self, n: &SVector<T, D>) -> SVector<T, D> {
        let close = T::one() - T::of(1e-6);
        self.moving
            .iter()
            .find(|(m, _)| m.dot(n) > close)
            .map_or_else(SVector::zeros, |(_, v)| *v)
    }

    /// The share of a resolved model's walls: `Some` for density-map walls
    /// with no-slip ([`WallsModel::no_slip`]), on the map's resolution and
    /// layers.
    pub fn for_walls(walls: &WallsModel<D>) -> Result<Option<Self>, ParameterError> {
        match (walls.no_slip, walls.kind) {
            (
                Some(n),
                WallKind::DensityMap {
                    resolution,
                    h,
                    rest_density,
                    layer_spacing,
                    ..
                },
            ) => Self::new(
                n.kernel,
                h,
                rest_density,
                n.kinematic_viscosity,
                resolution,
                layer_spacing,
            )
            .map(|n| Some(n.with_moving(&walls.moving))),
            _ => Ok(None),
        }
    }

    /// Sample `k` of the table (`k` up to the resolution), `S(k h /
    /// resolution)`, for backends that interpolate it themselves (the GPU).
    #[must_use]
    pub fn entry(&self, k: usize) -> T {
        self.share[k.min(self.share.len() - 1)]
    }

    /// `S(phi)`: 0 for `phi >= h`, linear between samples, its value on the
    /// wall for a particle that has entered it.
    #[inline]
    pub fn share(&self, phi: T) -> T {
        let s = (phi * self.inv_h).max(T::zero());
        if s >= T::one() {
            return T::zero();
        }
        let n = self.share.len() - 1;
        let x = s * T::of(n as f64);
        let k = (x.floor().as_f64() as usize).min(n - 1);
        let u = x - T::of(k as f64);
        self.share[k] * (T::one() - u) + self.share[k + 1] * u
    }

    /// The acceleration of a particle of density `rho` from `sum`, the sum
    /// over the faces within h of [`share`](Self::share) times the
    /// particle's velocity relative to the face's: `nu (rho + rho0) / rho
    /// sum`.
    #[inline]
    pub fn acceleration(&self, sum: &SVector<T, D>, rho: T) -> SVector<T, D> {
        sum * (self.nu * (rho + self.rest_density) / rho)
    }
}

/// The viscous term's integrand over the plane (line in 2D) at distance
/// `t` from the particle, `int_plane (r^2 / (r^2 + eta^2)) W'(r) / r dA`.
fn viscous_plane<const D: usize>(kernel: &AnyKernel<f64, D>, t: f64, eta2: f64) -> f64 {
    let h = kernel.support();
    if t >= h {
        return 0.0;
    }
    let g = |r: f64| kernel.dw_dr(r) * r / (r * r + eta2);
    if D == 3 {
        integrate(&|r| g(r) * 2.0 * std::f64::consts::PI * r, t, h, 0.5 * h, 2)
    } else {
        line_integral(h, t, |_, r| g(r))
    }
}
