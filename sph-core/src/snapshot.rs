//! A backend-neutral copy of the particle state.

use nalgebra::SVector;

/// The particle state at one instant, in `f64` and in **original particle
/// order** (index k is the particle with id k), whatever order the backend
/// keeps internally.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot<const D: usize> {
    /// Simulated time.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// Particle ids, `0..len` in order.
    pub ids: Vec<u32>,
    /// Positions.
    pub positions: Vec<SVector<f64, D>>,
    /// Velocities.
    pub velocities: Vec<SVector<f64, D>>,
    /// Densities (including any wall contribution).
    pub densities: Vec<f64>,
    /// Pressures.
    pub pressures: Vec<f64>,
}

impl<const D: usize> Snapshot<D> {
    /// Number of particles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether there are no particles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// Total linear momentum `sum m_i v_i`, given each particle's mass in
    /// id order.
    #[must_use]
    pub fn momentum(&self, masses: &[f64]) -> SVector<f64, D> {
        self.velocities
            .iter()
            .zip(masses)
            .fold(SVector::zeros(), |acc, (v, m)| acc + v * *m)
    }
}
