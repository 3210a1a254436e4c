//! Contract (continuity density, `physics.density = continuity`):
//!
//! - Without diffusion, `d rho_i / dt` is the time derivative of the summed
//!   density at the same positions, walls included: `sum_j m_j v_ij . grad
//!   W_ij + rho0 grad(Gamma) . v_i` against a central difference of
//!   `sum_j m_j W_ij + rho0 Gamma(x_i)` along random velocities, in 2D and
//!   3D, beside a wall and in a tank's corner.
//! - The diffusion (Molteni & Colagrossi 2009) leaves the exact hydrostatic
//!   density of the equation of state nearly alone (its hydrostatic part is
//!   removed, Fourtakas et al. 2019, here by the trapezoid rule of `d rho /
//!   dy = -rho g / c^2(rho)`): on a column at rest with `rho(y)` the Tait
//!   law's hydrostatic density, the largest rate (at the one-sided top and
//!   bottom rows) is below 1/50 of the uncorrected diffusion's and below
//!   1/4 of the linear correction's (`rho0 g . x_ji / c0^2`, which leaves
//!   the law's curvature to diffuse in the interior).
//! - The diffusion conserves `sum_i V_i rho_i`'s rate (`sum_i V_i D_i = 0`)
//!   and, `dissipative`, cannot raise the total energy: `sum_i m_i p_i /
//!   rho_i^2 D_i <= 0` on columns whose density falls at 0.5 to 1.5 times
//!   the hydrostatic gradient, where the hydrostatic correction alone
//!   raises it in some.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use nalgebra::SVector;
use sph_boundaries::Walls;
use sph_core::OpenAxes;
use sph_core::model::Model;
use sph_core::scene::{BoundaryModel, DensitySpec, Scene, WallLayers};
use sph_cpu::neighbour_search::{Grid, NeighbourList, build};
use sph_cpu::{Serial, physics};

fn scene<const D: usize>(delta: f64, walls: bool) -> Scene {
    let mut s =
        Scene::from_toml_str(include_str!("../../sph-core/tests/data/minimal_2d.toml")).unwrap();
    s.dimension = D;
    s.fluid[0].origin = vec![0.05; D];
    s.fluid[0].counts = vec![4; D];
    s.fluid[0].spacing = 0.05;
    s.physics.smoothing_length = 0.15;
    s.physics.gravity = (0..D).map(|k| if k == 1 { -9.81 } else { 0.0 }).collect();
    s.physics.density = DensitySpec::Continuity {
        delta,
        dissipative: false,
    };
    s.boundary.geometry = sph_core::geometry::SdfSpec::InsideBox {
        center: vec![0.5; D],
        half_extents: vec![0.5; D],
    };
    s.boundary.model = if walls {
        BoundaryModel::DensityMap {
            resolution: 4096,
            layers: WallLayers::Continuum,
        }
    } else {
        BoundaryModel::None
    };
    s.boundary.guard = None;
    s
}

fn neighbours<const D: usize>(x: &[SVector<f64, D>], h: f64) -> NeighbourList {
    let mut list = NeighbourList::default();
    build(
        &Serial,
        &sph_core::Domain::open(),
        x,
        h,
        &mut Grid::default(),
        &mut list,
    );
    list
}

/// Summed density of particle `i` at positions `x`.
fn summed<const D: usize>(
    model: &Model<f64, D>,
    x: &[SVector<f64, D>],
    m: &[f64],
    i: usize,
) -> f64 {
    let nb = neighbours(x, model.h);
    let walls = Walls::new(&model.walls).unwrap();
    let wall = walls.sample(&x[i]);
    physics::density(model, OpenAxes, &walls, i, nb.of(i), x, m, wall.as_ref())
}

/// Pseudo-random numbers in [-1, 1) (no dependency, fixed sequence).
fn noise(k: &mut u64) -> f64 {
    *k = k
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*k >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

fn rate_is_the_summed_density_derivative<const D: usize>(origin: f64, beside_walls: bool) {
    let s = {
        let mut s = scene::<D>(0.0, true);
        s.fluid[0].origin = vec![origin; D];
        s
    };
    let model = Model::<f64, D>::new(&s).unwrap();
    let walls = Walls::new(&model.walls).unwrap();
    let c = model.density.continuity.unwrap();
    let mut seed = 7u64;
    let p = s.particles::<f64, D>();
    // A jittered lattice (no symmetry to hide a sign) and random velocities.
    let x: Vec<SVector<f64, D>> = p
        .positions
        .iter()
        .map(|x| x.map(|c| c + 0.01 * noise(&mut seed)))
        .collect();
    let v: Vec<SVector<f64, D>> = x
        .iter()
        .map(|_| SVector::from_fn(|_, _| noise(&mut seed)))
        .collect();
    let m = p.masses;
    let nb = neighbours(&x, model.h);
    let rho: Vec<f64> = (0..x.len()).map(|i| summed(&model, &x, &m, i)).collect();
    let q = vec![0.0; x.len()];
    let eps = 1e-6;
    let moved = |sign: f64| -> Vec<SVector<f64, D>> {
        x.iter()
            .zip(&v)
            .map(|(x, v)| x + v * (sign * eps))
            .collect()
    };
    let (ahead, behind) = (moved(1.0), moved(-1.0));
    let mut near_wall = 0;
    for i in 0..x.len() {
        let wall = walls.sample(&x[i]);
        near_wall += usize::from(wall.is_some());
        let rate = physics::density_rate(
            &model,
            OpenAxes,
            &walls,
            &c,
            i,
            nb.of(i),
            &x,
            &v,
            &m,
            &rho,
            &q,
            wall.as_ref(),
        );
        let fd = (summed(&model, &ahead, &m, i) - summed(&model, &behind, &m, i)) / (2.0 * eps);
        assert!(
            (rate - fd).abs() <= 1e-5 * fd.abs().max(rho[i]),
            "{D}D particle {i}: rate {rate}, d/dt of the sum {fd}"
        );
    }
    assert_eq!(
        near_wall > 0,
        beside_walls,
        "{D}D: particles within h of a wall"
    );
}

#[test]
fn rate_is_the_summed_density_derivative_beside_walls() {
    // Origin 0.05: the block sits in the tank's corner, its first row 0.05
    // from two (three) walls, within h = 0.15.
    rate_is_the_summed_density_derivative::<2>(0.05, true);
    rate_is_the_summed_density_derivative::<3>(0.05, true);
    // In the open: the fluid terms alone.
    rate_is_the_summed_density_derivative::<2>(0.4, false);
}

#[test]
fn diffusion_leaves_the_hydrostatic_density_alone() {
    let s = {
        let mut s = scene::<2>(0.1, false);
        s.fluid[0].counts = vec![8, 20];
        s.fluid[0].spacing = 0.025;
        s.physics.smoothing_length = 0.1;
        s.physics.eos = Some(sph_core::eos::EosSpec::Tait {
            sound_speed: 22.0,
            gamma: 7.0,
            clamp_negative: false,
        });
        s
    };
    let model = Model::<f64, 2>::new(&s).unwrap();
    let walls = Walls::new(&model.walls).unwrap();
    let c = model.density.continuity.unwrap();
    let p = s.particles::<f64, 2>();
    let x = p.positions;
    let top = x.iter().map(|x| x[1]).fold(f64::MIN, f64::max);
    // The Tait law's hydrostatic density below the top row, c0 = 10
    // sqrt(g H) as in the shipped tanks (1 % denser at the bottom).
    let Some(sph_core::eos::EosSpec::Tait {
        sound_speed: c0,
        gamma,
        ..
    }) = s.physics.eos
    else {
        panic!("minimal_2d has a Tait law");
    };
    let rho0 = s.physics.rest_density;
    let b = rho0 * c0 * c0 / gamma;
    let rho: Vec<f64> = x
        .iter()
        .map(|x| rho0 * (1.0 + rho0 * 9.81 * (top - x[1]) / b).powf(1.0 / gamma))
        .collect();
    assert!(rho.iter().copied().fold(0.0, f64::max) > 1.009 * rho0);
    let q: Vec<f64> = rho
        .iter()
        .map(|&r| r * model.pressure.eos.unwrap().drho_dp(r))
        .collect();
    let v = vec![SVector::zeros(); x.len()];
    let nb = neighbours(&x, model.h);
    // The linear correction: q = rho0 / c0^2 throughout; none: q = 0.
    let q_linear = vec![rho0 / (c0 * c0); x.len()];
    let q_none = vec![0.0; x.len()];
    let (mut worst, mut scale, mut linear) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..x.len() {
        let rate = |q: &[f64]| {
            physics::density_rate(
                &model,
                OpenAxes,
                &walls,
                &c,
                i,
                nb.of(i),
                &x,
                &v,
                &p.masses,
                &rho,
                q,
                None,
            )
            .abs()
        };
        worst = worst.max(rate(&q));
        scale = scale.max(rate(&q_none));
        linear = linear.max(rate(&q_linear));
    }
    // Measured: 0.47, 56 and 2.9 kg/m^3/s.
    assert!(
        worst < scale / 50.0 && worst < linear / 4.0,
        "diffusion of the hydrostatic density: {worst} (uncorrected {scale}, linear correction {linear})"
    );
}

/// The diffusion's rate of change of the total energy, `sum_i m_i p_i /
/// rho_i^2 D_i` (the internal energy's `du/drho = p / rho^2`), and of the
/// volume-weighted density `sum_i V_i D_i`, at rest (the flux vanishes) on
/// `x` with densities `rho`.
fn diffusion_rates(
    model: &Model<f64, 2>,
    c: &sph_core::model::Continuity<f64>,
    x: &[SVector<f64, 2>],
    m: &[f64],
    rho: &[f64],
) -> (f64, f64) {
    let walls = Walls::new(&model.walls).unwrap();
    let q: Vec<f64> = rho
        .iter()
        .map(|&r| r * model.pressure.eos.unwrap().drho_dp(r))
        .collect();
    let v = vec![SVector::zeros(); x.len()];
    let nb = neighbours(x, model.h);
    (0..x.len()).fold((0.0, 0.0), |(e, mass), i| {
        let d = physics::density_rate(
            model,
            OpenAxes,
            &walls,
            c,
            i,
            nb.of(i),
            x,
            &v,
            m,
            rho,
            &q,
            None,
        );
        let p = model.pressure.eos.unwrap().pressure(rho[i]);
        (
            e + m[i] * p / (rho[i] * rho[i]) * d,
            mass + m[i] / rho[i] * d,
        )
    })
}

#[test]
fn dissipative_diffusion_cannot_raise_the_energy() {
    // A column whose density falls with height at a random fraction of the
    // hydrostatic gradient (0.5 to 1.5), with noise of a sixth of one
    // layer's step: a profile less steep than the hydrostatic one is what
    // the hydrostatic correction alone pumps energy into.
    let mut s = scene::<2>(0.1, false);
    s.fluid[0].counts = vec![8, 20];
    s.fluid[0].spacing = 0.025;
    s.physics.smoothing_length = 0.1;
    let top = 0.05 + 19.0 * 0.025;
    let p = s.particles::<f64, 2>();
    let (x, m) = (p.positions, p.masses);
    let mut seed = 11u64;
    let mut raised = 0;
    for trial in 0..20 {
        let slope = 1.0 + 0.5 * noise(&mut seed);
        let rho: Vec<f64> = x
            .iter()
            .map(|x| 1000.0 * (1.0 + slope * 9.81 * (top - x[1]) / 400.0) + 0.1 * noise(&mut seed))
            .collect();
        for dissipative in [true, false] {
            s.physics.density = DensitySpec::Continuity {
                delta: 0.1,
                dissipative,
            };
            let model = Model::<f64, 2>::new(&s).unwrap();
            let c = model.density.continuity.unwrap();
            let (energy, mass) = diffusion_rates(&model, &c, &x, &m, &rho);
            assert!(mass.abs() < 1e-9, "trial {trial}: sum V_i D_i = {mass}");
            if dissipative {
                assert!(
                    energy <= 1e-12,
                    "trial {trial}: the dissipative diffusion raised the energy at {energy} W"
                );
            } else {
                raised += usize::from(energy > 0.0);
            }
        }
    }
    // The test can tell: without the sign kept some trials gain energy.
    assert!(
        raised > 0,
        "the hydrostatic correction alone never raised the energy"
    );
}
