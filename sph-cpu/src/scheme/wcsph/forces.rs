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
/// `i`, with only the terms the model holds; with `stiffness`, also the
/// density diffusion's stiffness bound ([`diffusion_stiffness`]), summed
/// over the same pairs (zero without).
#[inline]
#[allow(clippy::too_many_arguments)] // one particle: the model, its pairs, its wall, the CFL's need
pub(crate) fn acceleration<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    i: usize,
    neighbours: &[u32],
    s: &State<'_, T, D>,
    wall: Option<&WallSample<T, D>>,
    stiffness: Option<T>,
) -> (SVector<T, D>, T) {
    let (rhoi, pi) = (s.rho[i], s.p[i]);
    let kernel = &model.pressure.kernel;
    let (sum_p, sum_v, sum_k) = kernel.visit(PairSums {
        disp,
        model,
        i,
        neighbours,
        s,
        stiffness: stiffness.is_some(),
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
    (a, stiffness.map_or(T::zero(), |factor| factor * sum_k))
}

/// The density diffusion's stiffness bound of particle `i`, `k_i = D
/// sum_j V_j |gf_ij|` (`D = 2 delta h_s c0`, `V_j = m_j / rho_j`, `gf` the
/// density kernel's), the largest of which bounds the CFL step
/// ([`sph_core::diffusion_time_step`]): at least the diagonal of the
/// diffusion's Jacobian, whose pairs carry the factor `r^2 / (r^2 + eta^2)
/// <= 1` beside. Summed in the force pass ([`acceleration`]), on the step's
/// densities, which the continuity pass diffuses.
#[inline(always)]
fn diffusion_stiffness<T: Real>(volume_j: T, gf: T) -> T {
    volume_j * gf.abs()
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
    /// Sum the density diffusion's stiffness too.
    stiffness: bool,
}

impl<T: Real, const D: usize, P: Displace<T, D>> KernelVisitor<T, D> for PairSums<'_, T, D, P> {
    type Output = (SVector<T, D>, SVector<T, D>, T);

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
    /// factors), and the diffusion stiffness's without its factor `D`.
    #[inline]
    fn sums<K: Kernel<T, D>, const SYMMETRIC: bool>(
        &self,
        kernel: &K,
    ) -> (SVector<T, D>, SVector<T, D>, T) {
        let (s, model, i) = (self.s, self.model, self.i);
        let own = Own::of(s, i);
        let h = model.h;
        let constants = (h, T::of(0.01) * h * h, model.sound_speed);
        let mut sum_p = SVector::<T, D>::zeros();
        let mut sum_v = SVector::<T, D>::zeros();
        let mut sum_k = T::zero();
        // The density kernel's gf is the pressure kernel's where the two
        // roles share a kernel (every built-in scene).
        let density = &model.density.kernel;
        let shared = *density == model.pressure.kernel;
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
            if self.stiffness {
                let gd = if shared { gf } else { density.grad_factor(d) };
                sum_k += diffusion_stiffness(s.volume[j], gd);
            }
        });
        (sum_p, sum_v, sum_k)
    }
}
