//! The walls of the resolved model: the recipe (in f64, as the scene gives
//! it) from which each backend builds its wall model and tables.

use crate::geometry::SdfSpec;
use crate::kernels::KernelKind;
use crate::scene::PressureForm;
use nalgebra::SVector;

/// How fluid meets the walls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallKind {
    /// No wall forces (the geometry still bounds the statistics and the
    /// guard).
    None,
    /// The seed's penalty force `k_s (r - phi) grad phi` for `phi < r`.
    Penalty {
        /// k_s > 0.
        stiffness: f64,
        /// r > 0.
        particle_radius: f64,
    },
    /// Koschier & Bender's (2017) density map of the density kernel.
    DensityMap {
        /// Samples of the tabulated wall integral over [0, h].
        resolution: usize,
        /// The density kernel the map integrates.
        kernel: KernelKind,
        /// Its support h.
        h: f64,
        /// The wall's density (the fluid's rest density).
        rest_density: f64,
        /// The spacing of the solid's layers, or `None` for the continuum
        /// solid.
        layer_spacing: Option<f64>,
    },
}

/// The walls' share of Morris et al.'s (1997) viscosity, no-slip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoSlipModel {
    /// The fluid's kinematic viscosity nu (m^2/s), > 0.
    pub kinematic_viscosity: f64,
    /// The kernel of the viscosity's pair term (the pressure kernel).
    pub kernel: KernelKind,
}

/// Spalding's (1961) wall friction as the backends apply it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionModel {
    /// The fluid's kinematic viscosity nu (m^2/s).
    pub kinematic_viscosity: f64,
    /// The least wall distance a particle is taken to be at (half the
    /// smallest fluid spacing).
    pub min_distance: f64,
}

/// Everything about the walls, for backends to build their own from.
#[derive(Clone, Debug, PartialEq)]
pub struct WallsModel<const D: usize> {
    /// The container (validated SDF tree, positive in the fluid).
    pub geometry: SdfSpec,
    /// The boundary model.
    pub kind: WallKind,
    /// The non-penetration guard's margin, or `None`: no guard.
    pub guard_margin: Option<f64>,
    /// The walls' shear stress (density map only), or `None`: free slip.
    pub friction: Option<FrictionModel>,
    /// No-slip walls for Morris et al.'s viscosity (density map with
    /// `viscosity = { type = "morris" }`), or `None`.
    pub no_slip: Option<NoSlipModel>,
    /// The walls that move along themselves: each face's unit normal into
    /// the fluid and its velocity (`boundary.moving`); the others rest.
    pub moving: Vec<(SVector<f64, D>, SVector<f64, D>)>,
    /// The pressure form the wall's pressure force follows.
    pub form: PressureForm,
    /// Gravity (zero when none), for the hydrostatic wall pressure.
    pub gravity: SVector<f64, D>,
    /// `rho0 |g| h`, below which the wall's buoyancy is scaled down near a
    /// free surface (0 without gravity; backends floor it before dividing).
    pub surface_pressure: f64,
}

impl<const D: usize> WallsModel<D> {
    /// Whether the walls act on the fluid at all (any model but `none`).
    #[must_use]
    pub fn has_forces(&self) -> bool {
        !matches!(self.kind, WallKind::None)
    }

    /// Whether the walls are a density map.
    #[must_use]
    pub fn is_density_map(&self) -> bool {
        matches!(self.kind, WallKind::DensityMap { .. })
    }
}
