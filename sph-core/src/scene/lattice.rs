//! Particles of a fluid block.

use super::{FluidBlock, ParticleVolume, Physics, Scene};
use crate::Real;
use crate::eos::Eos;
use crate::kernels::{AnyKernel, lattice_sum};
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

    /// Mass of each particle of the block: `mass`, or its density (the
    /// rest density by default) times its [`ParticleVolume`]. Assumes the
    /// block and `physics` are valid for dimension `D`.
    #[must_use]
    pub fn particle_mass<const D: usize>(&self, physics: &Physics) -> f64 {
        let cell = self.spacing.powi(D as i32);
        let volume = match self.volume {
            ParticleVolume::Cell => cell,
            ParticleVolume::KernelSum => {
                AnyKernel::<f64, D>::new(physics.kernels.density, physics.smoothing_length)
                    .map_or(cell, |k| cell / lattice_sum(&k, self.spacing))
            }
        };
        self.mass
            .unwrap_or_else(|| self.density.unwrap_or(physics.rest_density) * volume)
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
    /// Densities at t = 0, where the continuity equation starts: the rest
    /// density, or a block's [`InitialFlow`](super::InitialFlow)'s (the
    /// summation density replaces them).
    pub densities: Vec<T>,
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
            densities: Vec::with_capacity(n),
        };
        let rho0 = self.physics.rest_density;
        let eos = self
            .physics
            .eos
            .as_ref()
            .and_then(|spec| Eos::<f64>::new(spec, rho0).ok());
        for block in &self.fluid {
            let mass = block.particle_mass::<D>(&self.physics);
            let m = T::of(mass);
            let v = block.velocity.as_deref().map_or_else(SVector::zeros, |v| {
                SVector::from_fn(|k, _| T::of(v.get(k).copied().unwrap_or(0.0)))
            });
            for x in block.lattice::<T, D>() {
                out.positions.push(x);
                match &block.flow {
                    None => {
                        out.velocities.push(v);
                        out.masses.push(m);
                        out.densities.push(T::of(rho0));
                    }
                    Some(flow) => {
                        let (u, p) = flow.at::<D>(std::array::from_fn(|k| x[k].as_f64()), rho0);
                        // Without a state equation (DFSPH solves for the
                        // pressure) the density is the rest density.
                        let rho = eos.and_then(|e| e.density(p)).unwrap_or(rho0);
                        out.velocities.push(SVector::from_fn(|k, _| T::of(u[k])));
                        // The block's volume holds that density.
                        out.masses.push(T::of(mass * rho / rho0));
                        out.densities.push(T::of(rho));
                    }
                }
            }
        }
        out
    }
}
