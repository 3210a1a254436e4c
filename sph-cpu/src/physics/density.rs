//! Density summation.

use crate::model::Model;
use nalgebra::SVector;
use sph_boundaries::WallSample;
use sph_core::Real;
use sph_core::kernels::{Kernel, KernelVisitor};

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
    let mut rho = model.density_kernel.visit(Sum {
        xi: x[i],
        neighbours,
        x,
        m,
    });
    if let Some(s) = wall {
        rho += model.walls.density(s);
    }
    rho
}

/// The fluid part of the sum, monomorphised per kernel.
struct Sum<'a, T, const D: usize> {
    xi: SVector<T, D>,
    neighbours: &'a [u32],
    x: &'a [SVector<T, D>],
    m: &'a [T],
}

impl<T: Real, const D: usize> KernelVisitor<T, D> for Sum<'_, T, D> {
    type Output = T;
    #[inline]
    fn visit<K: Kernel<T, D>>(self, kernel: &K) -> T {
        let mut rho = T::zero();
        for &j in self.neighbours {
            let j = j as usize;
            rho += self.m[j] * kernel.w((self.xi - self.x[j]).norm());
        }
        rho
    }
}
