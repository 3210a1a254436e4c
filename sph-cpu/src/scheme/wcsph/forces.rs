//! The wcsph scheme's acceleration of one particle: its force terms, one
//! line each (the terms themselves are in [`crate::physics`] and
//! `sph_boundaries`).

use crate::physics::{
    Own, State, for_each_pair, pressure_acceleration, pressure_pair, viscosity_acceleration,
    viscosity_pair,
};
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::kernels::{Kernel, KernelVisitor};
use sph_core::model::Model;
use sph_core::scene::PressureForm;
use sph_core::{Displace, Real};

/// `a_i = pressure + viscosity + body + wall + wall friction` for particle
/// `i`, with only the terms the model holds.
#[inline]
pub(crate) fn acceleration<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    i: usize,
    neighbours: &[u32],
    s: &State<'_, T, D>,
    wall: Option<&WallSample<T, D>>,
) -> SVector<T, D> {
    let (rhoi, pi) = (s.rho[i], s.p[i]);
    let kernel = &model.pressure.kernel;
    let (sum_p, sum_v) = kernel.visit(PairSums {
        disp,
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
        if let Some(f) = walls.no_slip(w, &s.x[i], &s.v[i], rhoi) {
            a += f;
        }
    }
    a
}

/// The pair sums of one particle in one loop over its neighbours,
/// monomorphised per pressure kernel and form: the matches
/// on the scene's choices happen once per particle, not once per neighbour.
struct PairSums<'a, T: Real, const D: usize, P> {
    disp: P,
    model: &'a Model<T, D>,
    i: usize,
    neighbours: &'a [u32],
    s: &'a State<'a, T, D>,
}

impl<T: Real, const D: usize, P: Displace<T, D>> KernelVisitor<T, D> for PairSums<'_, T, D, P> {
    type Output = (SVector<T, D>, SVector<T, D>);

    #[inline]
    fn visit<K: Kernel<T, D>>(self, kernel: &K) -> Self::Output {
        match self.model.pressure.form {
            PressureForm::Seed => self.sums::<K, false>(kernel),
            PressureForm::Symmetric => self.sums::<K, true>(kernel),
        }
    }
}

impl<T: Real, const D: usize, P: Displace<T, D>> PairSums<'_, T, D, P> {
    /// The pressure and viscosity pair sums (without their per-particle
    /// factors).
    #[inline]
    fn sums<K: Kernel<T, D>, const SYMMETRIC: bool>(
        &self,
        kernel: &K,
    ) -> (SVector<T, D>, SVector<T, D>) {
        let (s, model, i) = (self.s, self.model, self.i);
        let own = Own::of(s, i);
        let h = model.h;
        let constants = (h, T::of(0.01) * h * h, model.sound_speed);
        let mut sum_p = SVector::<T, D>::zeros();
        let mut sum_v = SVector::<T, D>::zeros();
        for_each_pair(self.disp, s.x[i], self.neighbours, s.x, |p| {
            let (j, r, d2) = (p.j, p.r, p.d2);
            if j == i {
                return;
            }
            let d = d2.sqrt();
            // grad W_ij = r * gf.
            let gf = kernel.grad_factor(d);
            sum_p += pressure_pair::<T, D, SYMMETRIC>(&own, s, j, &r, gf);
            if let Some(visc) = &model.viscosity {
                sum_v += viscosity_pair(visc, &own, s, j, &r, (d2, d, gf), constants);
            }
        });
        (sum_p, sum_v)
    }
}
