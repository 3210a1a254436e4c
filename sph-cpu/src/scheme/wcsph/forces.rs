//! The wcsph scheme's acceleration of one particle: its force terms, one
//! line each (the terms themselves are in [`crate::physics`] and
//! `sph_boundaries`).

use crate::physics::{
    State, pairs, pressure_acceleration, pressure_pair, viscosity_acceleration, viscosity_pair,
};
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::Real;
use sph_core::kernels::{Kernel, KernelVisitor};
use sph_core::model::Model;
use sph_core::scene::PressureForm;

/// `a_i = pressure + viscosity + body + wall + wall friction` for particle
/// `i`, with only the terms the model holds.
#[inline]
pub(crate) fn acceleration<T: Real, const D: usize>(
    model: &Model<T, D>,
    walls: &Walls<T, D>,
    i: usize,
    neighbours: &[u32],
    s: &State<'_, T, D>,
    wall: Option<&WallSample<T, D>>,
) -> SVector<T, D> {
    let (rhoi, pi) = (s.rho[i], s.p[i]);
    let (sum_p, sum_v) = model.pressure.kernel.visit(PairSums {
        model,
        i,
        neighbours,
        s,
    });
    let mut a = pressure_acceleration(model.pressure.form, sum_p, rhoi);
    if let Some(visc) = &model.viscosity {
        a += viscosity_acceleration(visc, sum_v, rhoi);
    }
    if let Some(g) = &model.gravity {
        a += g;
    }
    if let Some(w) = wall {
        a += walls.acceleration(w, pi, rhoi);
        if let Some(f) = walls.friction(w, &s.x[i], &s.v[i]) {
            a += f;
        }
    }
    a
}

/// The pair sums of one particle in one loop over its neighbours,
/// monomorphised per pressure kernel and form: the matches on the scene's
/// choices happen once per particle, not once per neighbour.
struct PairSums<'a, T: Real, const D: usize> {
    model: &'a Model<T, D>,
    i: usize,
    neighbours: &'a [u32],
    s: &'a State<'a, T, D>,
}

impl<T: Real, const D: usize> KernelVisitor<T, D> for PairSums<'_, T, D> {
    type Output = (SVector<T, D>, SVector<T, D>);

    #[inline]
    fn visit<K: Kernel<T, D>>(self, kernel: &K) -> Self::Output {
        match self.model.pressure.form {
            PressureForm::Seed => self.sums::<K, false>(kernel),
            PressureForm::Symmetric => self.sums::<K, true>(kernel),
        }
    }
}

impl<T: Real, const D: usize> PairSums<'_, T, D> {
    /// The pressure and viscosity pair sums (without their per-particle
    /// factors).
    #[inline]
    fn sums<K: Kernel<T, D>, const SYMMETRIC: bool>(
        &self,
        kernel: &K,
    ) -> (SVector<T, D>, SVector<T, D>) {
        let (s, model, i) = (self.s, self.model, self.i);
        let mut sum_p = SVector::<T, D>::zeros();
        let mut sum_v = SVector::<T, D>::zeros();
        for p in pairs(&model.domain, s.x[i], self.neighbours, s.x) {
            let (j, r, d2) = (p.j, p.r, p.d2);
            if j == i {
                continue;
            }
            let d = d2.sqrt();
            // grad W_ij = r * gf.
            let gf = kernel.grad_factor(d);
            sum_p += pressure_pair::<T, D, SYMMETRIC>(s, i, j, &r, gf);
            if let Some(visc) = &model.viscosity {
                sum_v += viscosity_pair(visc, s, i, j, &r, d2, d, gf, model.h, model.sound_speed);
            }
        }
        (sum_p, sum_v)
    }
}
