//! The acceleration of one particle.

use crate::model::{Model, Viscosity};
use nalgebra::SVector;
use sph_boundaries::WallSample;
use sph_core::Real;
use sph_core::kernels::{Kernel, KernelLaplacian};
use sph_core::scene::PressureForm;

/// Read-only particle state the force loop needs.
#[derive(Clone, Copy, Debug)]
pub struct State<'a, T, const D: usize> {
    /// Positions.
    pub x: &'a [SVector<T, D>],
    /// Velocities.
    pub v: &'a [SVector<T, D>],
    /// Masses.
    pub m: &'a [T],
    /// Densities.
    pub rho: &'a [T],
    /// Pressures.
    pub p: &'a [T],
}

/// `a_i = (pressure + viscosity + body + wall)` for particle `i`, with only
/// the terms the model holds.
///
/// Pressure, seed form (Mueller et al. 2003):
/// `-(1/rho_i) sum_j (p_i + p_j)/2 m_j/rho_j grad W_ij`;
/// symmetric form (Monaghan 1992): `-sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij`.
/// Both are antisymmetric in (i, j) once multiplied by m_i, so both conserve
/// momentum. Viscosity: Mueller `mu/rho_i sum_j (v_j - v_i) m_j/rho_j lap W_ij`
/// or Monaghan's `-sum_j m_j Pi_ij grad W_ij`.
#[inline]
pub fn acceleration<T: Real, const D: usize>(
    model: &Model<T, D>,
    i: usize,
    neighbours: &[u32],
    s: &State<'_, T, D>,
    wall: Option<&WallSample<T, D>>,
) -> SVector<T, D> {
    let (xi, vi, rhoi, pi) = (s.x[i], s.v[i], s.rho[i], s.p[i]);
    let half = T::of(0.5);
    let mut a_p = SVector::<T, D>::zeros();
    let mut a_v = SVector::<T, D>::zeros();
    let pi_over_rho2 = pi / (rhoi * rhoi);
    for &j in neighbours {
        let j = j as usize;
        if j == i {
            continue;
        }
        let r = xi - s.x[j];
        let grad = model.pressure_kernel.grad_w(&r);
        let (mj, rhoj, pj) = (s.m[j], s.rho[j], s.p[j]);
        match model.pressure_form {
            PressureForm::Seed => a_p -= grad * ((pi + pj) * half * mj / rhoj),
            PressureForm::Symmetric => a_p -= grad * (mj * (pi_over_rho2 + pj / (rhoj * rhoj))),
        }
        match &model.viscosity {
            None => {}
            Some(Viscosity::Mueller { kernel, .. }) => {
                a_v += (s.v[j] - vi) * (mj / rhoj * kernel.laplacian_w(r.norm()));
            }
            Some(Viscosity::Monaghan { alpha, beta }) => {
                let vr = (vi - s.v[j]).dot(&r);
                if vr < T::zero() {
                    let h = model.h;
                    let mu = h * vr / (r.norm_squared() + T::of(0.01) * h * h);
                    let rho_bar = (rhoi + rhoj) * half;
                    let pi_ij = (-*alpha * model.sound_speed * mu + *beta * mu * mu) / rho_bar;
                    a_v -= grad * (mj * pi_ij);
                }
            }
        }
    }
    let mut a = match model.pressure_form {
        PressureForm::Seed => a_p / rhoi,
        PressureForm::Symmetric => a_p,
    };
    if let Some(Viscosity::Mueller { mu, .. }) = &model.viscosity {
        a += a_v * (*mu / rhoi);
    } else {
        a += a_v;
    }
    if let Some(g) = &model.gravity {
        a += g;
    }
    if let Some(w) = wall {
        a += model.walls.acceleration(w, pi, rhoi);
    }
    a
}
