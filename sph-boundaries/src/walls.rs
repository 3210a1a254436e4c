//! A scene's walls: geometry, boundary model and guard, ready per particle.

use crate::{
    DensityMap, MorrisNoSlip, NonPenetrationGuard, Penalty, SpaldingFriction, wall_friction,
    wall_no_slip, wall_terms,
};
use nalgebra::SVector;
use sph_core::geometry::{Sdf, SdfTree};
use sph_core::model::{WallKind, WallsModel};
use sph_core::scene::{PressureForm, Scene};
use sph_core::{ParameterError, Real};

/// The boundary model of a scene, built.
#[derive(Clone, Debug, PartialEq)]
pub enum WallModel<T, const D: usize> {
    /// No wall forces.
    None,
    /// See [`Penalty`].
    Penalty(Penalty<T>),
    /// See [`DensityMap`].
    DensityMap(DensityMap<T, D>),
}

/// The wall as one particle sees it: distance and gradient of the SDF, and
/// (density map) the solid's share of the kernel over every wall within h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallSample<T, const D: usize> {
    /// Signed distance (positive in the fluid).
    pub phi: T,
    /// Unit gradient, pointing into the fluid.
    pub grad: SVector<T, D>,
    /// The solid's share of the kernel, Gamma, its gradient and the
    /// hydrostatic wall term ([`wall_terms`](crate::wall_terms); zero for
    /// the other models).
    pub terms: crate::WallTerms<T, D>,
}

/// Everything a backend needs to apply a scene's boundary to one particle.
///
/// # Example
/// ```
/// use sph_boundaries::Walls;
/// use sph_core::scene::Scene;
/// use nalgebra::Vector2;
/// let scene = Scene::from_toml_str(include_str!("../../sph-core/tests/data/minimal_2d.toml")).unwrap();
/// let walls = Walls::<f64, 2>::from_scene(&scene).unwrap();
/// let near_floor = walls.sample(&Vector2::new(1.0, 0.05)).expect("within h of the floor");
/// assert!(walls.density(&near_floor) > 0.0);
/// assert!(walls.sample(&Vector2::new(1.0, 1.0)).is_none(), "far from every wall: no work");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Walls<T: Real, const D: usize> {
    /// The geometry.
    pub sdf: SdfTree<T, D>,
    /// The boundary model.
    pub model: WallModel<T, D>,
    /// The guard, if the scene enables it.
    pub guard: Option<NonPenetrationGuard<T>>,
    /// The walls' shear stress, if the scene has any (density map only).
    pub friction: Option<SpaldingFriction<T>>,
    /// The walls' share of Morris et al.'s viscosity (density map with
    /// that viscosity only).
    pub no_slip: Option<MorrisNoSlip<T, D>>,
    form: PressureForm,
    range: T,
    gravity: SVector<T, D>,
    /// rho0 |g| h: the hydrostatic pressure one support below a surface.
    surface_pressure: T,
}

impl<T: Real, const D: usize> Walls<T, D> {
    /// Builds the walls of a (validated) scene.
    pub fn from_scene(scene: &Scene) -> Result<Self, ParameterError> {
        Self::new(&WallsModel::from_scene(scene)?)
    }

    /// Builds the walls of a resolved model.
    pub fn new(walls: &WallsModel<D>) -> Result<Self, ParameterError> {
        let sdf = walls.geometry.build::<T, D>()?;
        let model = match walls.kind {
            WallKind::None => WallModel::None,
            WallKind::Penalty {
                stiffness,
                particle_radius,
            } => WallModel::Penalty(Penalty::new(T::of(stiffness), T::of(particle_radius))?),
            WallKind::DensityMap { .. } => match DensityMap::for_walls(walls)? {
                Some(map) => WallModel::DensityMap(map),
                None => WallModel::None,
            },
        };
        let range = match &model {
            WallModel::None => T::zero(),
            WallModel::Penalty(p) => p.range(),
            WallModel::DensityMap(m) => m.range(),
        };
        let guard = walls
            .guard_margin
            .map(|margin| NonPenetrationGuard::new(T::of(margin)))
            .transpose()?;
        let friction = match (walls.friction, &model) {
            (None, _) => None,
            (Some(f), WallModel::DensityMap(_)) => Some(SpaldingFriction::new(
                T::of(f.kinematic_viscosity),
                T::of(f.min_distance),
            )?),
            (Some(_), _) => {
                return Err(ParameterError {
                    name: "boundary.friction".to_owned(),
                    message: "wall friction needs boundary.model = { type = \"density-map\" }"
                        .to_owned(),
                });
            }
        };
        let no_slip = MorrisNoSlip::for_walls(walls)?;
        Ok(Self {
            sdf,
            model,
            guard,
            friction,
            no_slip,
            form: walls.form,
            range,
            gravity: walls.gravity.map(T::of),
            surface_pressure: T::of(walls.surface_pressure.max(f64::MIN_POSITIVE)),
        })
    }

    /// The wall distance beyond which the model does nothing.
    pub fn range(&self) -> T {
        self.range
    }

    /// The wall as seen from `x`, or `None` when x is at least
    /// [`range`](Self::range) from every wall (then there is no wall work).
    #[inline]
    pub fn sample(&self, x: &SVector<T, D>) -> Option<WallSample<T, D>> {
        if matches!(self.model, WallModel::None) {
            return None;
        }
        let (phi, grad) = self.sdf.distance_and_gradient(x);
        if phi >= self.range {
            return None;
        }
        let terms = match &self.model {
            WallModel::DensityMap(m) => wall_terms(m, &self.sdf, x, (phi, grad), &self.gravity),
            _ => crate::WallTerms {
                share: T::zero(),
                share_grad: SVector::zeros(),
                hydrostatic_normal: SVector::zeros(),
                hydrostatic_tangential: SVector::zeros(),
            },
        };
        Some(WallSample { phi, grad, terms })
    }

    /// The wall's contribution to density (density map only).
    #[inline]
    pub fn density(&self, s: &WallSample<T, D>) -> T {
        match &self.model {
            WallModel::DensityMap(m) => m.rest_density() * s.terms.share,
            _ => T::zero(),
        }
    }

    /// The wall's contribution to `d rho / dt` of a particle moving with
    /// `v` (density map only): `rho0 grad(Gamma) . v`, the rate of change of
    /// [`density`](Self::density) at rest walls.
    #[inline]
    pub fn density_rate(&self, s: &WallSample<T, D>, v: &SVector<T, D>) -> T {
        match &self.model {
            WallModel::DensityMap(m) => m.rest_density() * s.terms.share_grad.dot(v),
            _ => T::zero(),
        }
    }

    /// `rho0 grad(Gamma)`: the gradient of the wall's share of density
    /// (density map only; zero otherwise), whose dot product with a
    /// velocity is [`density_rate`](Self::density_rate). DFSPH's wall
    /// pressure force is `-kappa_i` times it (Bender & Koschier 2017).
    #[inline]
    pub fn density_gradient(&self, s: &WallSample<T, D>) -> SVector<T, D> {
        match &self.model {
            WallModel::DensityMap(m) => s.terms.share_grad * m.rest_density(),
            _ => SVector::zeros(),
        }
    }

    /// The wall's acceleration on a particle with pressure `p` and density
    /// `rho`.
    #[inline]
    pub fn acceleration(&self, s: &WallSample<T, D>, p: T, rho: T) -> SVector<T, D> {
        match &self.model {
            WallModel::None => SVector::zeros(),
            WallModel::Penalty(w) => w.acceleration(s.phi, &s.grad),
            WallModel::DensityMap(m) => {
                m.share_pressure_acceleration(&s.terms.share_grad, p, rho, self.form)
                    + self.hydrostatic_acceleration(s, p, rho)
            }
        }
    }

    /// The density map's hydrostatic wall pressure term (Adami, Hu & Adams
    /// 2012: the wall's fluid at the particle's pressure plus
    /// `rho0 g . (y - x)`): the part of [`acceleration`](Self::acceleration)
    /// beyond the wall at the particle's own pressure; zero for other
    /// models.
    #[inline]
    pub fn hydrostatic_acceleration(&self, s: &WallSample<T, D>, p: T, rho: T) -> SVector<T, D> {
        match &self.model {
            WallModel::DensityMap(m) => {
                // Near a free surface (p below rho0 |g| h) the wall's
                // pressure above the particle would be negative: the
                // buoyancy along the wall is scaled by p / (rho0 |g| h).
                let scale = (p.max(T::zero()) / self.surface_pressure).min(T::one());
                let j = s.terms.hydrostatic_normal + s.terms.hydrostatic_tangential * scale;
                match self.form {
                    PressureForm::Symmetric => j,
                    PressureForm::Seed => j * (m.rest_density() / (T::of(2.0) * rho)),
                }
            }
            _ => SVector::zeros(),
        }
    }

    /// The walls' shear stress on a particle at `x` moving with `v`, as an
    /// acceleration ([`wall_friction`]); `None` without friction (so that
    /// scenes without it add nothing, not even a zero).
    #[inline]
    pub fn friction(
        &self,
        s: &WallSample<T, D>,
        x: &SVector<T, D>,
        v: &SVector<T, D>,
    ) -> Option<SVector<T, D>> {
        match (&self.friction, &self.model) {
            (Some(f), WallModel::DensityMap(m)) => {
                Some(wall_friction(m, f, &self.sdf, x, (s.phi, s.grad), v))
            }
            _ => None,
        }
    }

    /// The walls' share of Morris et al.'s viscosity on a particle at `x`
    /// of density `rho` moving with `v`, as an acceleration
    /// ([`wall_no_slip`]); `None` without no-slip walls.
    #[inline]
    pub fn no_slip(
        &self,
        s: &WallSample<T, D>,
        x: &SVector<T, D>,
        v: &SVector<T, D>,
        rho: T,
    ) -> Option<SVector<T, D>> {
        match (&self.no_slip, &self.model) {
            (Some(n), WallModel::DensityMap(m)) => Some(wall_no_slip(
                n,
                m.range(),
                &self.sdf,
                x,
                (s.phi, s.grad),
                v,
                rho,
            )),
            _ => None,
        }
    }

    /// Applies the guard, if any, to one particle; `true` if it acted.
    #[inline]
    pub fn guard(&self, x: &mut SVector<T, D>, v: &mut SVector<T, D>) -> bool {
        self.guard
            .as_ref()
            .is_some_and(|g| g.apply(&self.sdf, x, v))
    }

    /// Whether `x` is inside the solid (`phi < 0`); on the wall is not.
    #[inline]
    pub fn is_outside(&self, x: &SVector<T, D>) -> bool {
        self.sdf.distance(x) < T::zero()
    }
}
