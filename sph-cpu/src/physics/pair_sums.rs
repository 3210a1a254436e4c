//! A particle's force pair sums by lanes ([`sph_core::lanes`]): pressure,
//! viscosity and the density diffusion's stiffness bound in one loop over
//! its neighbours, each pair's terms as the scalar forms of
//! [`super::pressure_pair`] and [`super::viscosity_pair`] write them.
//! Neighbour `k` of a list adds to partial sum `k % BLOCK` and the
//! partials join in order, so a sum is bitwise the same under every
//! instruction set and on every executor.

use super::forces::{Own, State};
use crate::neighbour_search::NeighbourList;
use nalgebra::SVector;
use sph_core::kernels::{Kernel, KernelLaplacian, KernelVisitor};
use sph_core::lanes::{Arch, BLOCK, Lanes, Scalar, Simd, WithSimd, join};
use sph_core::model::{MORRIS_ETA2, Model, Viscosity};
use sph_core::scene::PressureForm;
use sph_core::{Displace, Real};

/// Which pair sums a pass needs beside the viscosity's (which the model's
/// viscosity, if any, decides).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Terms {
    /// The pressure sum (the weakly compressible schemes; DFSPH's solves
    /// take their own).
    pub pressure: bool,
    /// The density diffusion's stiffness bound `sum_j V_j |gf_ij|` on the
    /// density kernel (the CFL step's limit).
    pub stiffness: bool,
}

/// One particle's pair sums, without their per-particle factors: zero
/// where [`Terms`] or the model leave a term out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairSums<T, const D: usize> {
    /// Seed form (Mueller et al. 2003) `sum_j (p_i + p_j) m_j / rho_j grad
    /// W_ij`, symmetric form (Monaghan 1992) `sum_j m_j (p_i / rho_i^2 + p_j
    /// / rho_j^2) grad W_ij` ([`super::pressure_pair`]).
    pub pressure: SVector<T, D>,
    /// The viscosity's pair sum ([`super::viscosity_pair`]).
    pub viscosity: SVector<T, D>,
    /// `sum_j V_j |gf_ij|` on the density kernel.
    pub stiffness: T,
}

/// Calls `f(i, sums)` for each particle `i` of `start..start + count`, in
/// order, with its pair sums over its neighbours in `lists`; the kernel,
/// the pressure form and the instruction set chosen once for all of them.
#[inline]
#[allow(clippy::too_many_arguments)] // the particles: the model, their pairs, their state
pub fn pair_sums<T: Real, const D: usize, P: Displace<T, D>>(
    model: &Model<T, D>,
    disp: P,
    start: usize,
    count: usize,
    lists: &NeighbourList,
    s: &State<'_, T, D>,
    terms: Terms,
    f: impl FnMut(usize, PairSums<T, D>),
) {
    let run = Run {
        disp,
        model,
        start,
        count,
        lists,
        s,
        terms,
    };
    model.pressure.kernel.visit(ByKernel { run, f });
}

/// What a run of particles' sums read.
#[derive(Clone, Copy)]
struct Run<'a, T: Real, const D: usize, P> {
    disp: P,
    model: &'a Model<T, D>,
    start: usize,
    count: usize,
    lists: &'a NeighbourList,
    s: &'a State<'a, T, D>,
    terms: Terms,
}

/// [`pair_sums`] with the concrete pressure kernel.
struct ByKernel<'a, T: Real, const D: usize, P, F> {
    run: Run<'a, T, D, P>,
    f: F,
}

impl<T, const D: usize, P, F> KernelVisitor<T, D> for ByKernel<'_, T, D, P, F>
where
    T: Real,
    P: Displace<T, D>,
    F: FnMut(usize, PairSums<T, D>),
{
    type Output = ();

    #[inline]
    fn visit<K: Kernel<T, D>>(self, kernel: &K) {
        let (run, f) = (self.run, self.f);
        match run.model.pressure.form {
            PressureForm::Seed => {
                Arch::new().dispatch(ByLanes::<_, D, _, _, _, false> { run, kernel, f });
            }
            PressureForm::Symmetric => {
                Arch::new().dispatch(ByLanes::<_, D, _, _, _, true> { run, kernel, f });
            }
        }
    }
}

/// [`pair_sums`] under the instruction set pulp dispatches to, with the
/// pressure form `SYMMETRIC` (Monaghan 1992) or the seed's.
struct ByLanes<'a, 'k, T: Real, const D: usize, P, K, F, const SYMMETRIC: bool> {
    run: Run<'a, T, D, P>,
    kernel: &'k K,
    f: F,
}

impl<T, const D: usize, P, K, F, const SYMMETRIC: bool> WithSimd
    for ByLanes<'_, '_, T, D, P, K, F, SYMMETRIC>
where
    T: Real,
    P: Displace<T, D>,
    K: Kernel<T, D>,
    F: FnMut(usize, PairSums<T, D>),
{
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let l = Lanes::<S, T>::new(simd);
        match l.per_block() {
            Some(vectors) => self.each(l, vectors),
            None => self.each(Lanes::<Scalar, T>::new(Scalar::new()), BLOCK),
        }
    }
}

/// One block of a particle's neighbours, gathered in list order: the
/// displacements by component, the squared distances and what each term
/// reads of the neighbour. The particle itself and a short block's
/// missing neighbours have mass and volume 0 (and the particle's own
/// velocity and density), so every term they add is +0 or -0.
struct Block<T, const D: usize> {
    r: [[T; BLOCK]; D],
    d2: [T; BLOCK],
    m: [T; BLOCK],
    volume: [T; BLOCK],
    /// `p_j / rho_j^2` (symmetric form) or `p_j` (seed form).
    p: [T; BLOCK],
    rho: [T; BLOCK],
    v: [[T; BLOCK]; D],
}

impl<T: Real, const D: usize> Block<T, D> {
    /// Particle `i`'s neighbours `block` (at most [`BLOCK`]) gathered
    /// field by field, each field a loop over the whole block (unrolled,
    /// so that the arrays stay in registers and the lanes are built from
    /// them, not stored and loaded back), velocities, pressures (`p_j /
    /// rho_j^2` where `SYMMETRIC`) and densities where `(v, p, rho)` asks
    /// for them.
    #[inline(always)]
    fn gather<P: Displace<T, D>, const SYMMETRIC: bool>(
        run: &Run<'_, T, D, P>,
        i: usize,
        block: &[u32],
        (needs_v, needs_p, needs_rho): (bool, bool, bool),
    ) -> Self {
        let s = run.s;
        let xi = s.x[i];
        let mut js = [i; BLOCK];
        for (slot, j) in js.iter_mut().enumerate() {
            if let Some(&k) = block.get(slot) {
                *j = k as usize;
            }
        }
        let zeros = [T::zero(); BLOCK];
        let mut b = Self {
            r: [zeros; D],
            d2: zeros,
            m: zeros,
            volume: zeros,
            p: zeros,
            rho: zeros,
            v: [zeros; D],
        };
        for (slot, &j) in js.iter().enumerate() {
            let r = run.disp.displacement(&xi, &s.x[j]);
            for c in 0..D {
                b.r[c][slot] = r[c];
            }
            b.d2[slot] = r.norm_squared();
        }
        for (slot, &j) in js.iter().enumerate() {
            b.m[slot] = if j == i { T::zero() } else { s.m[j] };
        }
        for (slot, &j) in js.iter().enumerate() {
            b.volume[slot] = if j == i { T::zero() } else { s.volume[j] };
        }
        if needs_v {
            for (slot, &j) in js.iter().enumerate() {
                for c in 0..D {
                    b.v[c][slot] = s.v[j][c];
                }
            }
        }
        if needs_p {
            for (slot, &j) in js.iter().enumerate() {
                b.p[slot] = if SYMMETRIC { s.p_over_rho2[j] } else { s.p[j] };
            }
        }
        if needs_rho {
            for (slot, &j) in js.iter().enumerate() {
                b.rho[slot] = s.rho[j];
            }
        }
        b
    }
}

/// By lanes: `volume_j |gf|`, `volume_j` and `gf` a vector of pairs each
/// (the density diffusion's stiffness bound, `scheme::wcsph::forces`).
#[inline(always)]
fn stiffness_pair<S: Simd, T: Real>(l: Lanes<S, T>, volume_j: T::V<S>, gf: T::V<S>) -> T::V<S> {
    let zero = l.splat(T::zero());
    l.mul(
        volume_j,
        l.select(l.less_than(gf, zero), l.sub(zero, gf), gf),
    )
}

impl<T, const D: usize, P, K, F, const SYMMETRIC: bool> ByLanes<'_, '_, T, D, P, K, F, SYMMETRIC>
where
    T: Real,
    P: Displace<T, D>,
    K: Kernel<T, D>,
    F: FnMut(usize, PairSums<T, D>),
{
    /// Every particle's sums with `vectors` vectors of `l` to a block.
    #[inline(always)]
    fn each<S: Simd>(self, l: Lanes<S, T>, vectors: usize) {
        let (run, kernel, mut f) = (self.run, self.kernel, self.f);
        for i in run.start..run.start + run.count {
            f(i, Self::sums(&run, kernel, l, vectors, i));
        }
    }

    /// Particle `i`'s sums: each block of its list gathered, then its
    /// pairs' terms by lanes.
    #[inline(always)]
    fn sums<S: Simd>(
        p: &Run<'_, T, D, P>,
        kernel: &K,
        l: Lanes<S, T>,
        vectors: usize,
        i: usize,
    ) -> PairSums<T, D> {
        let (s, model) = (p.s, p.model);
        let own = Own::of(s, i);
        let h = model.h;
        let visc = model.viscosity.as_ref();
        // The density kernel's gf is the pressure kernel's where the two
        // roles share a kernel (every built-in scene).
        let density = &model.density.kernel;
        let shared = *density == model.pressure.kernel;
        let w = l.width();
        let zero = l.splat(T::zero());
        let (mut sp, mut sv, mut sk) = ([[zero; BLOCK]; D], [[zero; BLOCK]; D], [zero; BLOCK]);
        let own_p = l.splat(if SYMMETRIC { own.p_over_rho2 } else { own.p });
        let own_rho = l.splat(own.rho);
        let own_v: [T::V<S>; D] = std::array::from_fn(|c| l.splat(own.v[c]));
        // Monaghan's constants (`crate::physics::viscosity_pair`).
        let (lh, eps2, c0) = (
            l.splat(h),
            l.splat(T::of(0.01) * h * h),
            l.splat(model.sound_speed),
        );
        let eta2 = l.splat(h * h * T::of(MORRIS_ETA2));
        let half = l.splat(T::of(0.5));
        let one = l.splat(T::one());
        // What the terms read of a neighbour beside its displacement, mass
        // and volume, and whether they take the pressure kernel's gf.
        let (needs_v, needs_p) = (visc.is_some(), p.terms.pressure);
        let needs_rho = matches!(
            visc,
            Some(Viscosity::Morris { .. } | Viscosity::Monaghan { .. })
        );
        let needs_gf = needs_p || needs_rho || (p.terms.stiffness && shared);
        for block in p.lists.of(i).chunks(BLOCK) {
            let b = Block::gather::<_, SYMMETRIC>(p, i, block, (needs_v, needs_p, needs_rho));
            for v in 0..vectors {
                let lanes = v * w..(v + 1) * w;
                let load = |x: &[T; BLOCK]| l.load(&x[lanes.clone()]);
                let (d2, m, vol) = (load(&b.d2), load(&b.m), load(&b.volume));
                let r: [T::V<S>; D] = std::array::from_fn(|c| load(&b.r[c]));
                let d = l.sqrt(d2);
                // grad W_ij = r gf, r = x_i - x_j.
                let gf = if needs_gf {
                    kernel.grad_factor_lanes(l, d)
                } else {
                    zero
                };
                // Monaghan (1992) `m_j (p_i / rho_i^2 + p_j / rho_j^2)` or
                // the seed's `(p_i + p_j) m_j / rho_j`, times gf.
                if p.terms.pressure {
                    let coef = if SYMMETRIC {
                        l.mul(l.mul(m, l.add(own_p, load(&b.p))), gf)
                    } else {
                        l.mul(l.mul(l.add(own_p, load(&b.p)), vol), gf)
                    };
                    for c in 0..D {
                        sp[c][v] = l.add(sp[c][v], l.mul(r[c], coef));
                    }
                }
                if let Some(visc) = visc {
                    let vj: [T::V<S>; D] = std::array::from_fn(|c| load(&b.v[c]));
                    match visc {
                        Viscosity::Mueller { kernel, .. } => {
                            // (v_j - v_i) m_j / rho_j lap W_ij.
                            let q = l.mul(vol, l.each(d, |d| kernel.laplacian_w(d)));
                            for c in 0..D {
                                sv[c][v] = l.add(sv[c][v], l.mul(l.sub(vj[c], own_v[c]), q));
                            }
                        }
                        Viscosity::Morris { .. } => {
                            // m_j (rho_i + rho_j) / (rho_i rho_j) r^2 gf /
                            // (r^2 + eta^2) (v_i - v_j).
                            let rho_j = load(&b.rho);
                            let q = l.div(l.add(own_rho, rho_j), l.mul(own_rho, rho_j));
                            let q = l.mul(l.mul(l.mul(m, q), d2), gf);
                            let q = l.div(q, l.add(d2, eta2));
                            for c in 0..D {
                                sv[c][v] = l.add(sv[c][v], l.mul(l.sub(own_v[c], vj[c]), q));
                            }
                        }
                        Viscosity::Monaghan { alpha, beta } => {
                            // -m_j Pi_ij grad W_ij, vr = min((v_i - v_j) .
                            // r, 0), written with one division.
                            let mut vr = l.mul(l.sub(own_v[0], vj[0]), r[0]);
                            for c in 1..D {
                                vr = l.add(vr, l.mul(l.sub(own_v[c], vj[c]), r[c]));
                            }
                            let vr = l.select(l.less_than(vr, zero), vr, zero);
                            let rho_bar = l.mul(l.add(own_rho, load(&b.rho)), half);
                            let inv = l.div(one, l.mul(l.add(d2, eps2), rho_bar));
                            let mu = l.mul(l.mul(l.mul(lh, vr), rho_bar), inv);
                            let (alpha, beta) = (l.splat(*alpha), l.splat(*beta));
                            let pi = l.mul(
                                l.mul(l.mul(lh, vr), inv),
                                l.sub(l.mul(beta, mu), l.mul(alpha, c0)),
                            );
                            let q = l.mul(l.mul(m, pi), gf);
                            for c in 0..D {
                                sv[c][v] = l.sub(sv[c][v], l.mul(r[c], q));
                            }
                        }
                    }
                }
                if p.terms.stiffness {
                    let gd = if shared {
                        gf
                    } else {
                        density.grad_factor_lanes(l, d)
                    };
                    sk[v] = l.add(sk[v], stiffness_pair(l, vol, gd));
                }
            }
        }
        let joined = |acc: &[T::V<S>; BLOCK]| {
            let mut partials = [T::zero(); BLOCK];
            for (v, a) in acc.iter().enumerate().take(vectors) {
                l.store(*a, &mut partials[v * w..(v + 1) * w]);
            }
            join(&partials)
        };
        PairSums {
            pressure: SVector::from_fn(|c, _| joined(&sp[c])),
            viscosity: SVector::from_fn(|c, _| joined(&sv[c])),
            stiffness: joined(&sk),
        }
    }
}

#[cfg(test)]
mod tests {
    //! Contract: the lane sums are the scalar pair terms
    //! ([`super::super::pressure_pair`], [`super::super::viscosity_pair`],
    //! `V_j |gf_ij|`) summed over each particle's list, to rounding (f64:
    //! within 1e-12 of the sum of the terms' magnitudes), for both pressure
    //! forms and every viscosity, in 2D and 3D.

    use super::*;
    use crate::physics::{for_each_pair, pressure_pair, viscosity_pair};
    use crate::{CpuSolver, Serial};
    use sph_core::OpenAxes;
    use sph_core::scene::{Scene, ViscositySpec};

    fn check<const D: usize>(scene: &Scene) {
        let mut s =
            CpuSolver::<f64, D, Serial>::new(scene, Serial).unwrap_or_else(|e| panic!("{e}"));
        for _ in 0..5 {
            sph_core::Solver::step(&mut s).unwrap_or_else(|e| panic!("{e}"));
        }
        s.neighbour_stage();
        s.density_stage();
        s.force_stage();
        let model = &s.model;
        let state = crate::physics::force_state!(s);
        let n = s.x.len();
        let terms = Terms {
            pressure: true,
            stiffness: true,
        };
        let symmetric = model.pressure.form == PressureForm::Symmetric;
        let h = model.h;
        let constants = (h, 0.01 * h * h, model.sound_speed);
        let mut moving = 0.0f64;
        pair_sums(
            model,
            OpenAxes,
            0,
            n,
            &s.neighbours,
            &state,
            terms,
            |i, sums| {
                let own = Own::of(&state, i);
                let (mut p, mut v, mut k) =
                    (SVector::<f64, D>::zeros(), SVector::<f64, D>::zeros(), 0.0);
                let (mut pa, mut va, mut ka) = (0.0f64, 0.0f64, 0.0f64);
                for_each_pair(OpenAxes, state.x[i], s.neighbours.of(i), state.x, |q| {
                    if q.j == i {
                        return;
                    }
                    let d = q.d2.sqrt();
                    let gf = model.pressure.kernel.grad_factor(d);
                    let tp = if symmetric {
                        pressure_pair::<f64, D, true>(&own, &state, q.j, &q.r, gf)
                    } else {
                        pressure_pair::<f64, D, false>(&own, &state, q.j, &q.r, gf)
                    };
                    p += tp;
                    pa += tp.abs().sum();
                    if let Some(visc) = &model.viscosity {
                        let tv =
                            viscosity_pair(visc, &own, &state, q.j, &q.r, (q.d2, d, gf), constants);
                        v += tv;
                        va += tv.abs().sum();
                    }
                    let tk = state.volume[q.j] * model.density.kernel.grad_factor(d).abs();
                    k += tk;
                    ka += tk;
                });
                moving = moving.max(va);
                let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
                for c in 0..D {
                    assert!(
                        close(sums.pressure[c], p[c], pa),
                        "{i} pressure {} vs {}",
                        sums.pressure[c],
                        p[c]
                    );
                    assert!(
                        close(sums.viscosity[c], v[c], va),
                        "{i} viscosity {} vs {}",
                        sums.viscosity[c],
                        v[c]
                    );
                }
                assert!(
                    close(sums.stiffness, k, ka),
                    "{i} stiffness {} vs {k}",
                    sums.stiffness
                );
            },
        );
        if model.viscosity.is_some() {
            assert!(moving > 0.0, "the viscosity's terms take part");
        }
    }

    fn scene(text: &str) -> Scene {
        Scene::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn the_lane_sums_are_the_pair_terms_summed() {
        let base = scene(include_str!("../../../scenes/dam-break-2d.toml"));
        let viscosities = [
            ViscositySpec::Monaghan {
                alpha: 0.02,
                beta: 0.5,
            },
            ViscositySpec::Mueller { mu: 1.0 },
            ViscositySpec::Morris { nu: 1e-3 },
            ViscositySpec::None,
        ];
        for form in [PressureForm::Symmetric, PressureForm::Seed] {
            for visc in &viscosities {
                let mut scene = base.clone();
                scene.physics.pressure_form = Some(form);
                scene.physics.viscosity = *visc;
                check::<2>(&scene);
            }
        }
        check::<3>(&scene(include_str!("../../../scenes/bowl-3d.toml")));
    }
}
