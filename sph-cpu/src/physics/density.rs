//! Density summation.

use crate::model::Model;
use nalgebra::SVector;
use sph_boundaries::WallSample;
use sph_core::Real;
use sph_core::kernels::Kernel;

/// `rho_i = sum_j m_j W(|x_i - x_j|)` over the neighbours (i itself
/// included), plus the wall's share when the boundary model has one.
#[inline]
pub fn density<T: Real, const D: usize>(
    model: &Model<T, D>,
    i: usize,
    neighbours: &[u32],
    x: &[SVector<T, D>],
    m: &[T],
    wall: Option<&WallSample<T, D>>,
) -> T {
    let xi = x[i];
    let mut rho = T::zero();
    for &j in neighbours {
        let j = j as usize;
        rho += m[j] * model.density_kernel.w((xi - x[j]).norm());
    }
    if let Some(s) = wall {
        rho += model.walls.density(s);
    }
    rho
}
