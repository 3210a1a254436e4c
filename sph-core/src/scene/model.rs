//! The scene's data types.

use super::{InitialFlow, PressureSolver, ShiftingSpec};
use crate::eos::EosSpec;
use crate::geometry::SdfSpec;
use crate::kernels::KernelKind;
use serde::{Deserialize, Serialize};

/// A complete simulation set-up. See `scenes/*.toml` for commented examples.
///
/// # Example
/// ```
/// use sph_core::scene::Scene;
/// let scene = Scene::from_toml_str(r#"
///     name = "tiny"
///     dimension = 2
///     [[fluid]]
///     origin = [0.1, 0.1]
///     counts = [4, 4]
///     spacing = 0.1
///     [physics]
///     smoothing_length = 0.2
///     rest_density = 1000.0
///     gravity = [0.0, -9.81]
///     kernels = { density = "cubic-spline", pressure = "cubic-spline", viscosity = "viscosity" }
///     eos = { type = "tait", sound_speed = 20.0, gamma = 7.0 }
///     viscosity = { type = "none" }
///     [boundary]
///     geometry = { type = "inside-box", center = [1.0, 1.0], half_extents = [1.0, 1.0] }
///     model = { type = "density-map" }
///     [time]
///     duration = 1.0
///     step = { type = "fixed", dt = 1e-4 }
/// "#).unwrap();
/// assert_eq!(scene.particle_count(), 16);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short name (`seed-1`), used for run directories.
    pub name: String,
    /// What the scene models, one or two sentences.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Blocks of fluid particles on lattices; at least one.
    pub fluid: Vec<FluidBlock>,
    /// The physical model.
    pub physics: Physics,
    /// Walls: geometry and how fluid meets them.
    pub boundary: Boundary,
    /// Duration and time stepping.
    pub time: Time,
    /// Output cadence.
    #[serde(default)]
    pub output: Output,
    /// Numerical housekeeping.
    #[serde(default)]
    pub numerics: Numerics,
    /// The simulation box and its periodic axes; absent: all of space,
    /// nothing wraps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<DomainSpec>,
    /// Pressure sensors and height gauges (`[[probe]]`), written to the
    /// run's `probes.csv`.
    #[serde(default, rename = "probe", skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<super::ProbeSpec>,
}

/// `[domain]`: a box `[lower, upper]` with a periodic flag per axis. A
/// particle that leaves through a periodic face comes back through the
/// opposite one, and pairs interact across the wrap by the minimum image
/// ([`crate::Domain::displacement`]); open axes are unbounded (the walls
/// bound the fluid there). A periodic axis is at least two supports long,
/// so that no pair meets twice.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// The lower corner, one value per dimension.
    pub lower: Vec<f64>,
    /// The upper corner.
    pub upper: Vec<f64>,
    /// Which axes wrap, one flag per dimension.
    pub periodic: Vec<bool>,
}

/// A block of particles at rest (or moving together) on a lattice:
/// `origin + spacing * (i, j[, k])` for `i < counts[0]`, ...
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    /// Position of particle (0, 0[, 0]).
    pub origin: Vec<f64>,
    /// Particles along each axis, each >= 1.
    pub counts: Vec<u64>,
    /// Lattice spacing, > 0.
    pub spacing: f64,
    /// Mass of each particle. Give at most one of `mass` and `density`;
    /// with neither, the mass is `rest_density * volume`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Density the block represents: mass = `density * volume`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// The particle volume that the block's density (or the rest density)
    /// is multiplied by when `mass` is not given: the lattice cell
    /// (default) or the kernel-sum volume.
    #[serde(default, skip_serializing_if = "ParticleVolume::is_cell")]
    pub volume: ParticleVolume,
    /// Initial velocity of every particle (default zero).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
    /// A flow field the block starts with instead: each particle's
    /// velocity and, through the equation of state, its density from the
    /// flow's pressure (not with `velocity`, `mass` or `density`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow: Option<InitialFlow>,
}

/// The volume each particle of a block stands for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParticleVolume {
    /// The lattice cell, `spacing^D`: the summation density of the block at
    /// rest is then its density times the density kernel's
    /// [`lattice_sum`](crate::kernels::lattice_sum) (1.0105 for Wendland C2
    /// with support 2.6 spacings in 2D: 1 % too dense, which a stiff
    /// equation of state turns into pressure before anything moves).
    #[default]
    Cell,
    /// `spacing^D / lattice_sum` of the density kernel: the inverse of the
    /// summed kernel, the volume the particle occupies in the density sum
    /// (as SPH codes that take the volume from the kernel sum do), so the
    /// block at rest sums to its density exactly, away from its surface.
    KernelSum,
}

impl ParticleVolume {
    /// Whether this is the default, [`ParticleVolume::Cell`].
    #[must_use]
    pub fn is_cell(&self) -> bool {
        *self == Self::Cell
    }
}

/// The physical model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Kernel support radius h (the grid's cell size), > 0.
    pub smoothing_length: f64,
    /// Rest density rho0, > 0.
    pub rest_density: f64,
    /// Gravity vector, one entry per dimension.
    pub gravity: Vec<f64>,
    /// Kernel for each role.
    pub kernels: Kernels,
    /// How pressure is found: from the equation of state (the default) or
    /// by DFSPH's implicit solve.
    #[serde(default, skip_serializing_if = "PressureSolver::is_state_equation")]
    pub pressure: PressureSolver,
    /// Equation of state: required by the state-equation pressure, refused
    /// by DFSPH (which has none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eos: Option<EosSpec>,
    /// Form of the pressure force ([`Physics::pressure_form`] when absent:
    /// the seed's for the state equation, symmetric for DFSPH, which has no
    /// other).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_form: Option<PressureForm>,
    /// Viscosity model.
    pub viscosity: ViscositySpec,
    /// Dynamic relaxation for a settling phase (none by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Damping>,
    /// How each particle's density is found (summation by default).
    #[serde(default, skip_serializing_if = "DensitySpec::is_summation")]
    pub density: DensitySpec,
    /// Particle shifting; absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shifting: Option<ShiftingSpec>,
}

/// How each particle's density is found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum DensitySpec {
    /// `rho_i = sum_j m_j W_ij` (plus the walls' share) from the positions
    /// alone. At a free surface the sum lacks the neighbours above and the
    /// density falls short of rho0.
    #[default]
    Summation,
    /// The continuity equation `d rho_i / dt = sum_j m_j v_ij . grad W_ij`
    /// (plus the walls' rate), from rho0 at t = 0, with the density
    /// diffusion of Molteni & Colagrossi (2009), `delta h_s c0 sum_j
    /// psi_ij . grad W_ij m_j / rho_j`, `psi_ij = 2 (rho_j - rho_i -
    /// rho^H_ji) x_ji / (r^2 + 0.01 h_s^2)` with the hydrostatic part
    /// removed (Fourtakas et al. 2019, who take `rho^H_ji = rho0 g . x_ji /
    /// c0^2`; here `(q_i + q_j) / 2 g . x_ji` with `q = rho drho/dp`, exact
    /// to second order for any law, taken at rest density below it,
    /// `Eos::hydrostatic_q`), `h_s = h / 2` the smoothing length of
    /// a support `h`. A free surface
    /// keeps rho0, and the pressure there falls to zero. With
    /// `[physics.pressure] type = "dfsph"` (CPU backends, `delta = 0`
    /// only: the diffusion's rate needs a speed of sound) the rate is the
    /// pressure system's own divergence, and each step's new density is
    /// the density solve's prediction.
    Continuity {
        /// The diffusion coefficient delta in [0, 1] (0.1 is usual; 0:
        /// none).
        #[serde(default = "default_delta")]
        delta: f64,
        /// Limit each pair's diffused excess (what is left of `rho_j -
        /// rho_i` after the hydrostatic part) to `minmod(excess, rho_j -
        /// rho_i)`: zero unless both have one sign, never more than the
        /// density difference itself, continuous in both (default false).
        /// The diffusion then cannot raise the total energy: it
        /// changes it at the rate `K/2 sum_ij V_i V_j w_ij (p_i/rho_i -
        /// p_j/rho_j) e_ij`, `e_ij` the pair's diffused excess and `w_ij >=
        /// 0`, and `p / rho` grows with rho, so every pair's share is <= 0.
        /// Without it the hydrostatic correction pumps energy in wherever
        /// the discrete equilibrium departs from the exact profile (a
        /// settled 2D tank gained 0.04 J/s, the diffusion's own rate,
        /// linearly for seconds); the price is a weaker hold on that
        /// profile (docs/validation.md).
        #[serde(default)]
        dissipative: bool,
    },
}

fn default_delta() -> f64 {
    0.1
}

impl DensitySpec {
    /// Whether this is [`DensitySpec::Summation`].
    #[must_use]
    pub fn is_summation(&self) -> bool {
        matches!(self, Self::Summation)
    }
}

/// Dynamic relaxation: while the simulated time is below `until`, every
/// velocity relaxes at `rate`, integrated implicitly
/// (`v <- (v + a dt) / (1 + rate dt)`, stable for any dt). A tank brought to
/// rest this way reaches its hydrostatic state in a few `1/rate` instead of
/// ringing with its acoustic modes; after `until` the physics is undamped.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Damping {
    /// Relaxation rate in 1/s, > 0.
    pub rate: f64,
    /// Simulated time at which damping ends, > 0.
    pub until: f64,
}

/// The kernel used in each role.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Kernels {
    /// Density summation (needs a finite W(0): not `viscosity`).
    pub density: KernelKind,
    /// Pressure gradient (and Monaghan viscosity).
    pub pressure: KernelKind,
    /// Mueller viscosity's Laplacian (needs a Laplacian: not `spiky`).
    pub viscosity: KernelKind,
}

/// How the pressure force is discretised.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PressureForm {
    /// The seed's `-sum (p_i + p_j)/2 m_j/rho_j grad W` (Mueller 2003).
    #[default]
    Seed,
    /// `-rho_i sum m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W`, which conserves
    /// momentum exactly (Monaghan 1992).
    Symmetric,
}

/// The viscosity model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ViscositySpec {
    /// No viscosity: the solver has no viscosity loop.
    None,
    /// Mueller et al. 2003: `mu sum (v_j - v_i) m_j/rho_j lap W`.
    Mueller {
        /// Dynamic viscosity mu >= 0.
        mu: f64,
    },
    /// The laminar viscosity of Morris, Fox & Zhu (1997): `nu sum m_j
    /// (rho_i + rho_j) / (rho_i rho_j) (r_ij . grad W_ij) / (r_ij^2 +
    /// eta^2) v_ij`, a Laplacian that converges to the Navier-Stokes term
    /// `nu lap v` (on the pressure kernel; `eta = 0.01 h`,
    /// `sph_core::model::MORRIS_ETA2`). Against density-map walls the
    /// walls are no-slip (`sph_boundaries::MorrisNoSlip`).
    Morris {
        /// Kinematic viscosity nu >= 0, m^2/s (water: 1e-6).
        nu: f64,
    },
    /// Monaghan (1992) artificial viscosity, with `alpha` (linear) and
    /// `beta` (quadratic, default 0) terms.
    Monaghan {
        /// alpha >= 0 (typically 0.01 to 0.1).
        alpha: f64,
        /// beta >= 0.
        #[serde(default)]
        beta: f64,
    },
}

/// Walls: the geometry and how fluid meets it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Boundary {
    /// Where the fluid may be (positive inside the fluid's domain).
    pub geometry: SdfSpec,
    /// The boundary model.
    pub model: BoundaryModel,
    /// The last-resort non-penetration guard; absent: off.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard: Option<Guard>,
    /// Shear stress of the walls on the fluid; absent: free slip (no
    /// tangential force).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<WallFriction>,
    /// Walls that move along themselves (a belt, a lid, Couette's plate):
    /// at most [`MAX_MOVING_WALLS`] faces of an `inside-box` container,
    /// each named by its normal into the fluid; the others are at rest.
    /// They act through Morris et al.'s viscosity's no-slip share.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub moving: Vec<MovingWall>,
}

/// The most walls a scene may move ([`Boundary::moving`]).
pub const MAX_MOVING_WALLS: usize = 2;

/// One face of the container moving along itself with a set velocity (its
/// position does not change).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingWall {
    /// The face's normal into the fluid (the top wall of a box: `[0, -1]`),
    /// any length.
    pub normal: Vec<f64>,
    /// Its velocity, m/s, along the face (no component along the normal).
    pub velocity: Vec<f64>,
}

/// The walls' shear stress on the fluid beside them.
///
/// At the resolutions SPH affords, the boundary layer of a real flow is far
/// thinner than a particle spacing: a no-slip condition imposed on the
/// particles resolves none of it and barely slows the fluid, while the
/// real wall's stress does. A wall function supplies that stress from the
/// particle's own distance and tangential speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum WallFriction {
    /// Spalding's (1961) law of the wall for a hydraulically smooth wall,
    /// one formula from the viscous sublayer (`u+ = y+`) through the buffer
    /// layer to the log law (von Karman constant 0.4, B = 5.5):
    /// `y+ = u+ + e^(-kappa B) (e^(kappa u+) - 1 - kappa u+ - (kappa u+)^2/2 - (kappa u+)^3/6)`.
    /// Needs the density-map walls.
    Spalding {
        /// The fluid's kinematic viscosity nu > 0 (m^2/s; water at 20 C:
        /// 1.0e-6).
        kinematic_viscosity: f64,
    },
}

/// How fluid meets walls.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum BoundaryModel {
    /// No wall forces (the geometry still bounds the statistics).
    None,
    /// The seed's penalty force `k_s (r - phi) grad phi` (times rho) when
    /// `phi < r`.
    Penalty {
        /// k_s > 0.
        stiffness: f64,
        /// r > 0.
        particle_radius: f64,
    },
    /// Koschier & Bender (2017) density map, planar-wall approximation.
    DensityMap {
        /// Samples of the tabulated wall integral over [0, h] (>= 16).
        #[serde(default = "default_table_resolution")]
        resolution: usize,
        /// How the solid is spread across the wall (default
        /// `continuum`).
        #[serde(default)]
        layers: WallLayers,
    },
}

/// How the density map spreads the solid across a wall.
///
/// The map stands for the fluid the wall replaces. Fluid particles lie in
/// layers at half a spacing, one and a half, ... from a wall; the
/// continuum solid of Koschier & Bender (2017) is what those layers
/// become as the spacing goes to zero, and at a finite spacing it differs
/// from their mirror image by the midpoint rule's error, layer by layer:
/// on a 2D lattice at rest under 0.5 m of water (h = 4 spacings) the
/// floor's first three layers then carry a net force of -0.87, +0.40 and
/// +0.43 g, and the layered solid leaves at most 0.006 g
/// (sph-boundaries/tests/layered_walls.rs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WallLayers {
    /// Koschier & Bender's continuum solid.
    #[default]
    Continuum,
    /// The solid as sheets at `(k + 1/2) s` beyond the wall, `s` the
    /// smallest spacing of the scene's fluid blocks, each continuous along
    /// the wall: the mirror image of the fluid's layers, so a lattice at
    /// rest is balanced layer by layer. On hydrostatic-2d it lowers the
    /// whole column's pressure error from 0.37 % to 0.21 % and the
    /// bottom's from -0.56 % to -0.06 %; on hydrostatic-3d (h = 3.5
    /// spacings, a small tank whose edges and corners the product rule
    /// approximates) it raises the error from 1.7 % to 2.2 %
    /// (docs/validation.md).
    FluidSpacing,
}

impl WallLayers {
    /// Every layering, for sweeps and property tests.
    pub const ALL: [WallLayers; 2] = [WallLayers::Continuum, WallLayers::FluidSpacing];
}

fn default_table_resolution() -> usize {
    1024
}

/// The non-penetration guard: a particle closer than `margin` to the wall
/// is put back at `phi = margin` and loses its velocity into the wall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guard {
    /// Distance from the wall the guard keeps, >= 0.
    pub margin: f64,
}

/// Duration and time stepping.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Simulated time to run, > 0.
    pub duration: f64,
    /// How dt is chosen.
    pub step: TimeStep,
}

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TimeStep {
    /// A fixed dt.
    Fixed {
        /// dt > 0.
        dt: f64,
    },
    /// `dt = min(l_v h/(c + v_max), l_f sqrt(h/a_max), l_nu h^2/nu,
    /// l_delta / k_max)`, clamped to `[dt_min, dt_max]`; `k_max` is the
    /// continuity density's diffusion stiffness
    /// ([`diffusion_time_step`](crate::diffusion_time_step)), with no
    /// limit where the scene has no density diffusion.
    Cfl {
        /// Advection/sound factor l_v in (0, 1].
        #[serde(default = "default_lambda_v")]
        lambda_v: f64,
        /// Force factor l_f in (0, 1].
        #[serde(default = "default_lambda_f")]
        lambda_f: f64,
        /// Viscous factor l_nu in (0, 1].
        #[serde(default = "default_lambda_nu")]
        lambda_nu: f64,
        /// Density-diffusion factor l_delta in (0, 1]: 1 is the bound under
        /// which the explicit diffusion is proven stable.
        #[serde(default = "default_lambda_delta")]
        lambda_delta: f64,
        /// Lower bound, > 0: a step below it stops the run as unstable.
        dt_min: f64,
        /// Upper bound, >= dt_min.
        dt_max: f64,
    },
}

fn default_lambda_v() -> f64 {
    0.4
}
fn default_lambda_f() -> f64 {
    0.25
}
fn default_lambda_nu() -> f64 {
    0.125
}
fn default_lambda_delta() -> f64 {
    0.5
}

/// Output cadence.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Write a frame every this many steps (>= 1); step 0 and the last step
    /// are always written.
    pub every: u64,
    /// Sample the probes every this many seconds of simulated time (the
    /// steps land on each sample's time); absent: after every step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub probe_interval: Option<f64>,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            every: 10,
            probe_interval: None,
        }
    }
}

/// Numerical housekeeping that does not change the physics.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Reorder particle arrays by cell (Z-order) every this many steps
    /// (>= 1), for memory locality.
    #[serde(default = "default_reorder_every")]
    pub reorder_every: u64,
    /// A particle faster than this stops the run as unstable. Default: 100
    /// times the speed of sound of the equation of state (weakly
    /// compressible SPH assumes flow speeds far below it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_limit: Option<f64>,
}

fn default_reorder_every() -> u64 {
    64
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            reorder_every: default_reorder_every(),
            speed_limit: None,
        }
    }
}
