//! How much memory a run of a scene needs, estimated before anything is
//! allocated, so that a run too large for the machine is refused with both
//! figures instead of failing in the allocator after minutes of set-up.
//!
//! The estimate counts, per particle, what each backend keeps:
//! - the CPU solvers: `7 D + 12` reals of state and scratch (positions,
//!   velocities, their next values and the accelerations: `5 D`; mass,
//!   density, pressure and their next values, the continuity terms, `p /
//!   rho^2`, the volume: 9; the wall sample: distance, gradient, the
//!   solid's kernel share and its gradient, `2 D + 3`), 4-byte neighbour
//!   indices for the neighbours of a particle at rest density, twice over
//!   (a growing list's capacity reaches twice its length), and `64 + 8 D`
//!   bytes of grid, ids and ordering; with DFSPH's pressure solver, its
//!   work arrays beside: each pair's cached gradient (`D` reals a
//!   neighbour, twice over for the growing buffers' capacity), the
//!   factors, source, stiffnesses, previous stiffnesses, residual and
//!   summed densities (6 reals), the pressure accelerations and total
//!   gradients (`2 D`) and the 3 carried fields: `(2 D n + 2 D + 9)` reals;
//! - the GPU solver, on the host: the generated particles in f64 and their
//!   f32 copies for upload (`32 D + 96` bytes); its device buffers are
//!   estimated apart ([`MemoryEstimate::device`]; DFSPH's add 5 f32
//!   arrays, 2 of vec4s and 3 carried fields: 64 bytes) and checked
//!   against the device's own limits when the solver is built;
//! - the output: one snapshot in f64 (`16 D + 20` bytes) and the text of
//!   one frame (at most 225 bytes a particle: 24 characters for each of
//!   the VTK file's 8 numbers, 11 for each of its 3 integers).
//!
//! Measured (sph-cli/tests/memory_limits.rs: the growth of peak resident
//! memory from a 1,000-particle run to a large one, 3 steps with VTK and
//! CSV frames, on the development VM): see that test's output for the
//! ratios of estimate to measurement, held within [1, 2].

use crate::{Backend, Precision};
use sph_core::scene::Scene;

/// A run's memory, in bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MemoryEstimate {
    /// Particles the scene starts with.
    pub particles: u64,
    /// Mean neighbours of a particle at rest density (itself included).
    pub neighbours: f64,
    /// Host memory of the solver.
    pub solver: f64,
    /// Host memory of the output (a snapshot and a frame's text).
    pub output: f64,
    /// Device memory (GPU backend only; 0 on the CPU backends).
    pub device: f64,
}

impl MemoryEstimate {
    /// Host memory in all: solver and output.
    #[must_use]
    pub fn host(&self) -> f64 {
        self.solver + self.output
    }
}

/// The memory a run of `scene` on `backend` in `precision` needs. The
/// scene need not be validated: an entry it cannot use (a negative spacing,
/// say) counts as no neighbours, and validation reports it.
///
/// # Example
/// ```
/// use sph::core::scene::Scene;
/// use sph::{Backend, Precision};
/// let scene = Scene::from_toml_str(sph::scenes::builtin("dam-break-2d").unwrap()).unwrap();
/// let m = sph::memory::estimate(&scene, Backend::Serial, Precision::F64);
/// assert_eq!(m.particles, 3200);
/// assert!(m.host() > 3200.0 * 400.0 && m.host() < 3200.0 * 1000.0);
/// // DFSPH keeps each pair's gradient and its solves' arrays besides.
/// let dfsph = Scene::from_toml_str(sph::scenes::builtin("dam-break-2d-dfsph").unwrap()).unwrap();
/// let md = sph::memory::estimate(&dfsph, Backend::Serial, Precision::F64);
/// assert!(md.solver > m.solver + 3200.0 * 8.0 * 4.0 * md.neighbours);
/// ```
#[must_use]
pub fn estimate(scene: &Scene, backend: Backend, precision: Precision) -> MemoryEstimate {
    let d = if scene.dimension == 2 { 2.0 } else { 3.0 };
    let n = scene
        .fluid
        .iter()
        .map(|b| b.counts.iter().try_fold(1u64, |acc, c| acc.checked_mul(*c)))
        .try_fold(0u64, |acc, c| acc.checked_add(c?))
        .unwrap_or(u64::MAX);
    // No particle has more neighbours than there are particles.
    let neighbours = neighbours_at_rest(scene).min(n as f64);
    let real = match (backend, precision) {
        (Backend::Gpu, _) | (_, Precision::F32) => 4.0,
        (_, Precision::F64) => 8.0,
    };
    let dfsph = !scene.physics.pressure.is_state_equation();
    let per = match backend {
        Backend::Serial | Backend::Rayon => {
            let solve = if dfsph {
                (2.0 * d * neighbours + 2.0 * d + 9.0) * real
            } else {
                0.0
            };
            (7.0 * d + 12.0) * real + 4.0 * neighbours * 2.0 + 64.0 + 8.0 * d + solve
        }
        Backend::Gpu => 32.0 * d + 96.0,
    };
    let device = match backend {
        // State, next state and sort scratch as vec4s, the hash and cell
        // tables, and the lists; DFSPH's work buffers.
        Backend::Gpu => {
            let solve = if dfsph {
                5.0 * 4.0 + 2.0 * 16.0 + 3.0 * 4.0
            } else {
                0.0
            };
            6.0 * 16.0 + 32.0 + 4.0 * neighbours * 2.0 + solve
        }
        _ => 0.0,
    };
    let output = 16.0 * d + 20.0 + 225.0;
    let n = n as f64;
    MemoryEstimate {
        particles: n as u64,
        neighbours,
        solver: n * per,
        output: n * output,
        device: n * device,
    }
}

/// Neighbours within the support `h` of a particle at rest density: the
/// support's volume over the particle volume `m / rho0`, for the densest
/// block; 0 where the scene gives no usable values.
fn neighbours_at_rest(scene: &Scene) -> f64 {
    let h = scene.physics.smoothing_length;
    let rho0 = scene.physics.rest_density;
    let ball = match scene.dimension {
        2 => std::f64::consts::PI * h * h,
        _ => 4.0 / 3.0 * std::f64::consts::PI * h * h * h,
    };
    let usable = |x: f64| x.is_finite() && x > 0.0;
    if !(usable(h) && usable(rho0)) {
        return 0.0;
    }
    scene
        .fluid
        .iter()
        .filter(|b| usable(b.spacing))
        .map(|b| {
            let m = if scene.dimension == 2 {
                b.particle_mass::<2>(&scene.physics)
            } else {
                b.particle_mass::<3>(&scene.physics)
            };
            if usable(m) { ball * rho0 / m } else { 0.0 }
        })
        .filter(|n| n.is_finite())
        .fold(0.0, f64::max)
}
