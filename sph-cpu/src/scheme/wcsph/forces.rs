//! The wcsph scheme's acceleration of each particle: its force terms, one
//! line each (the per-particle terms are in [`crate::physics`] and
//! `sph_boundaries`), over its pair sums by lanes
//! ([`crate::physics::pair_sums`]).

use crate::neighbour_search::NeighbourList;
use crate::physics::{
    PairSums, State, Terms, pair_sums, pressure_acceleration, viscosity_acceleration,
};
use nalgebra::SVector;
use sph_boundaries::{WallSample, Walls};
use sph_core::model::Model;
use sph_core::{Displace, Real};

/// The accelerations `a_i = pressure + viscosity + body + wall + wall
/// friction` of particles `start..start + a.len()` into `a`, with only the
/// terms the model holds; with `stiffness` (the factor `D = 2 delta h_s
/// c0`), also each one's density diffusion stiffness bound `k_i = D sum_j
/// V_j |gf_ij|` into `k` (`V_j = m_j / rho_j`, `gf` the density kernel's;
/// zero without), summed over the same pairs. The largest `k_i` bounds
/// the CFL step ([`sph_core::diffusion_time_step`]): it is at least the
/// diagonal of the diffusion's Jacobian, whose pairs carry the factor `r^2
/// / (r^2 + eta^2) <= 1` beside; summed on the step's densities, which
/// the continuity pass diffuses.
#[inline]
#[allow(clippy::too_many_arguments)] // the particles: the model, their pairs, their walls, the CFL's need
pub(crate) fn accelerations<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    walls: &Walls<T, D>,
    start: usize,
    lists: &NeighbourList,
    s: &State<'_, T, D>,
    wall: &[Option<WallSample<T, D>>],
    stiffness: Option<T>,
    (a, k): (&mut [SVector<T, D>], &mut [T]),
) {
    let terms = Terms {
        pressure: true,
        stiffness: stiffness.is_some(),
    };
    pair_sums(model, disp, start, a.len(), lists, s, terms, |i, sums| {
        let (rhoi, pi) = (s.rho[i], s.p[i]);
        let PairSums {
            pressure,
            viscosity,
            stiffness: sum_k,
        } = sums;
        let mut acc = pressure_acceleration(model.pressure.form, pressure, rhoi);
        if let Some(visc) = &model.viscosity {
            acc += viscosity_acceleration(visc, viscosity, rhoi);
        }
        if let Some(g) = &model.gravity {
            acc += g;
        }
        if let Some(w) = wall.get(i).and_then(Option::as_ref) {
            acc += walls.acceleration(w, pi, rhoi);
            if let Some(f) = walls.friction(w, &s.x[i], &s.v[i]) {
                acc += f;
            }
            if let Some(f) = walls.no_slip(w, &s.x[i], &s.v[i], rhoi) {
                acc += f;
            }
        }
        a[i - start] = acc;
        k[i - start] = stiffness.map_or(T::zero(), |factor| factor * sum_k);
    });
}
