//! Particles of a fluid block.

use super::{FluidBlock, Scene};
use crate::Real;
use nalgebra::SVector;

impl FluidBlock {
    /// Number of particles in the block.
    #[must_use]
    pub fn particle_count(&self) -> u64 {
        self.counts.iter().product()
    }

    /// Particle positions, x fastest (then y, then z). Assumes the block is
    /// valid for dimension `D`.
    pub fn lattice<T: Real, const D: usize>(&self) -> impl Iterator<Item = SVector<T, D>> + '_ {
        crate::constants::assert_dimension::<D>();
        let n = self.particle_count();
        (0..n).map(move |mut k| {
            let mut x = SVector::<T, D>::zeros();
            for d in 0..D {
                let c = self.counts.get(d).copied().unwrap_or(1).max(1);
                let i = k % c;
                k /= c;
                let o = self.origin.get(d).copied().unwrap_or(0.0);
                x[d] = T::of(o + self.spacing * i as f64);
            }
            x
        })
    }

    /// Mass of each particle of the block.
    #[must_use]
    pub fn particle_mass(&self, dim: usize, rest_density: f64) -> f64 {
        let volume = self.spacing.powi(dim as i32);
        self.mass
            .unwrap_or_else(|| self.density.unwrap_or(rest_density) * volume)
    }
}

/// Initial particle state of a whole scene, in id order.
#[derive(Clone, Debug, PartialEq)]
pub struct Particles<T: Real, const D: usize> {
    /// Positions.
    pub positions: Vec<SVector<T, D>>,
    /// Velocities.
    pub velocities: Vec<SVector<T, D>>,
    /// Masses.
    pub masses: Vec<T>,
}

impl Scene {
    /// Total number of particles.
    #[must_use]
    pub fn particle_count(&self) -> u64 {
        self.fluid.iter().map(FluidBlock::particle_count).sum()
    }

    /// The initial particles, blocks in order (ids 0..n). Assumes the scene
    /// is valid for dimension `D`.
    #[must_use]
    pub fn particles<T: Real, const D: usize>(&self) -> Particles<T, D> {
        let n = usize::try_from(self.particle_count()).unwrap_or(usize::MAX);
        let mut out = Particles {
            positions: Vec::with_capacity(n),
            velocities: Vec::with_capacity(n),
            masses: Vec::with_capacity(n),
        };
        for block in &self.fluid {
            let m = T::of(block.particle_mass(D, self.physics.rest_density));
            let v = block.velocity.as_deref().map_or_else(SVector::zeros, |v| {
                SVector::from_fn(|k, _| T::of(v.get(k).copied().unwrap_or(0.0)))
            });
            for x in block.lattice::<T, D>() {
                out.positions.push(x);
                out.velocities.push(v);
                out.masses.push(m);
            }
        }
        out
    }
}
