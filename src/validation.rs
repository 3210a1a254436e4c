//! Error measures against exact and experimental results, shared by the
//! validation tests (tests/hydrostatic_tank.rs, tests/dam_break_front.rs)
//! and `sph report`.
//!
//! - [`surge_front_error`]: the dam break's surge front against Martin &
//!   Moyce (1952), either or both of their series
//!   ([`reynolds_matched_viscosity`]: the walls' friction at an
//!   experiment's Reynolds number).
//! - [`hydrostatic_error`]: a settled tank's pressure against
//!   `p = rho0 |g| (H - y)`.
//! - [`taylor_green_error`]: the Taylor-Green vortex's speed against the
//!   exact decay, as PySPH measures it.
//! - [`channel`]: the series solutions of Poiseuille and Couette flow.
//! - [`lobovsky`]: the Lobovsky et al. (2014) dam break's front and wall
//!   pressures against the experiments' median and band.

use crate::core::eos::EosSpec;
use crate::core::geometry::SdfSpec;
use crate::core::scene::Scene;
use crate::core::{Snapshot, Solver, SolverError};
use nalgebra::SVector;
use std::collections::HashMap;

pub mod channel;
pub mod lobovsky;

/// Martin, J.C. & Moyce, W.J. (1952), "An experimental study of the collapse
/// of liquid columns on a rigid horizontal plane", Phil. Trans. R. Soc. A
/// 244: surge front Z = x / a against T = t sqrt(2 g / a) for a column of
/// width a and height 2a, two column sizes (digitised points as distributed
/// with PySPH).
pub const MARTIN_MOYCE_CSV: &str = include_str!("../data/martin_moyce_1952_n2_surge_front.csv");

/// Water's kinematic viscosity at 20 C (m^2/s).
pub const WATER_KINEMATIC_VISCOSITY: f64 = 1.0e-6;

/// Martin & Moyce's series and the width a of each one's column (m):
/// 1.125 in and 2.25 in.
pub const MARTIN_MOYCE_COLUMNS: [(&str, f64); 2] = [("a=1.125in", 0.028575), ("a=2.25in", 0.05715)];

/// The kinematic viscosity that gives the dam break of `scene` (its column
/// `fluid[0].counts[0] * spacing` wide) the Reynolds number `sqrt(g a^3) /
/// nu` of a water column `a_experiment` wide under the same gravity:
/// `nu_water (a / a_experiment)^(3/2)`. With gravity the Froude scaling
/// already holds, so the scene then runs the experiment's flow at its own
/// size (surface tension, which neither models, aside).
#[must_use]
pub fn reynolds_matched_viscosity(scene: &Scene, a_experiment: f64) -> f64 {
    let a = scene.fluid[0].counts[0] as f64 * scene.fluid[0].spacing;
    WATER_KINEMATIC_VISCOSITY * (a / a_experiment).powf(1.5)
}

/// One measured point of a series.
#[derive(Clone, Debug, PartialEq)]
pub struct SurgePoint {
    /// The series (`a=1.125in`, `a=2.25in`).
    pub series: String,
    /// Dimensionless time T.
    pub t: f64,
    /// Dimensionless front position Z.
    pub z: f64,
}

/// Martin & Moyce's points.
#[must_use]
pub fn martin_moyce() -> Vec<SurgePoint> {
    MARTIN_MOYCE_CSV
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("series") && !l.trim().is_empty())
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some(SurgePoint {
                series: f.first()?.to_string(),
                t: f.get(1)?.parse().ok()?,
                z: f.get(2)?.parse().ok()?,
            })
        })
        .collect()
}

/// The largest x of a particle with more than `min` others within `h`
/// (the surge's leading particles, not a droplet thrown ahead), by a cell
/// grid of side h.
#[must_use]
pub fn surge_front(positions: &[SVector<f64, 2>], h: f64, min: usize) -> f64 {
    let cell = |x: &SVector<f64, 2>| ((x[0] / h).floor() as i64, (x[1] / h).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, x) in positions.iter().enumerate() {
        grid.entry(cell(x)).or_default().push(i);
    }
    let h2 = h * h;
    positions
        .iter()
        .filter(|x| {
            let (cx, cy) = cell(x);
            let mut count = 0;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if let Some(list) = grid.get(&(cx + dx, cy + dy)) {
                        count += list
                            .iter()
                            .filter(|&&j| (*x - positions[j]).norm_squared() < h2)
                            .count();
                    }
                }
            }
            count > min + 1 // itself included
        })
        .map(|x| x[0])
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The dam break's surge front against Martin & Moyce.
#[derive(Clone, Debug, PartialEq)]
pub struct SurgeFront {
    /// Per series: the mean relative error of Z over its points in the
    /// window.
    pub mean_error: Vec<(String, f64)>,
    /// The simulated (T, Z) at each experimental time.
    pub simulated: Vec<(f64, f64)>,
    /// The simulated (T, Z) at the [`FRONT_SPEED_SAMPLES`] times evenly
    /// spaced over [`FRONT_SPEED_WINDOW`], its ends included: the same
    /// times for every run, whichever series it compares with.
    pub speed_samples: Vec<(f64, f64)>,
    /// The simulated front's speed dZ/dT over [`FRONT_SPEED_WINDOW`]: the
    /// least-squares slope of `speed_samples`.
    pub speed: f64,
    /// Per series: the experiment's front speed over the same window
    /// (least-squares slope of its points there) and the relative error of
    /// the simulated speed against it.
    pub speed_error: Vec<(String, f64, f64)>,
}

/// The window `[T0, T1]` of the front-speed comparison: past the release
/// (before T = 1.2 Martin & Moyce's front moves at half the speed any
/// instantaneous release gives, docs/validation.md) to the end of the
/// data.
pub const FRONT_SPEED_WINDOW: (f64, f64) = (1.6, 3.0);

/// How many evenly spaced times of [`FRONT_SPEED_WINDOW`] the simulated
/// front's speed is fitted on. Fitted on the experiments' own times
/// instead, a run against one series (two of its points fall in the
/// window) and a run against both (five) measure different slopes of the
/// same front: the friction run's two-point slope came out above the
/// free-slip run's five-point one although its front was behind at every
/// time.
pub const FRONT_SPEED_SAMPLES: usize = 15;

/// The least-squares slope of `points` (x, y); `NaN` for fewer than two
/// distinct x.
#[must_use]
pub fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    if sxx > 0.0 { sxy / sxx } else { f64::NAN }
}

/// Runs the dam break `solver` of `scene` (a column of width
/// `fluid[0].counts[0] * spacing` from x = 0) through Martin & Moyce's times
/// in `0.8 <= T <= 3` (and the [`FRONT_SPEED_SAMPLES`] times of the speed
/// window) and compares its surge front (more than 4 neighbours within h)
/// with theirs, position and speed: with the one `series` named, or with
/// both.
pub fn surge_front_error(
    solver: &mut dyn Solver<2>,
    scene: &Scene,
    series: Option<&str>,
) -> Result<SurgeFront, SolverError> {
    let a = scene.fluid[0].counts[0] as f64 * scene.fluid[0].spacing;
    let g = -scene.physics.gravity[1];
    let scale = (2.0 * g / a).sqrt();
    let h = scene.physics.smoothing_length;
    let mut points: Vec<SurgePoint> = martin_moyce()
        .into_iter()
        .filter(|p| (0.8..=3.0).contains(&p.t) && series.is_none_or(|s| s == p.series))
        .collect();
    points.sort_by(|p, q| p.t.total_cmp(&q.t));
    let (t0, t1) = FRONT_SPEED_WINDOW;
    let window = |t: f64| (t0..=t1).contains(&t);
    let last = (FRONT_SPEED_SAMPLES - 1) as f64;
    let grid: Vec<f64> = (0..FRONT_SPEED_SAMPLES)
        .map(|k| t0 + (t1 - t0) * k as f64 / last)
        .collect();
    // Every time either list asks for, in order: the solver only advances.
    let mut times: Vec<f64> = points
        .iter()
        .map(|p| p.t)
        .chain(grid.iter().copied())
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let mut fronts = Vec::with_capacity(times.len());
    for &t in &times {
        solver.advance_to(t / scale)?;
        fronts.push((t, surge_front(&solver.snapshot()?.positions, h, 4) / a));
    }
    let front_at = |t: f64| {
        fronts
            .iter()
            .find(|(tf, _)| *tf == t)
            .map_or(f64::NAN, |&(_, z)| z)
    };
    let mut errors: Vec<(String, Vec<f64>)> = Vec::new();
    let mut simulated = Vec::new();
    for p in &points {
        let z = front_at(p.t);
        simulated.push((p.t, z));
        let e = (z - p.z).abs() / p.z;
        match errors.iter_mut().find(|(s, _)| *s == p.series) {
            Some((_, v)) => v.push(e),
            None => errors.push((p.series.clone(), vec![e])),
        }
    }
    let speed_samples: Vec<(f64, f64)> = grid.iter().map(|&t| (t, front_at(t))).collect();
    let speed = slope(&speed_samples);
    let speed_error = errors
        .iter()
        .map(|(name, _)| {
            let data: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.series == *name && window(p.t))
                .map(|p| (p.t, p.z))
                .collect();
            let measured = slope(&data);
            (name.clone(), measured, speed / measured - 1.0)
        })
        .collect();
    Ok(SurgeFront {
        mean_error: errors
            .into_iter()
            .map(|(s, e)| (s, e.iter().sum::<f64>() / e.len() as f64))
            .collect(),
        simulated,
        speed_samples,
        speed,
        speed_error,
    })
}

/// What a settled tank measured against its exact hydrostatic pressure
/// ([`hydrostatic_pressure`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Hydrostatic {
    /// Relative L2 error of the time-averaged pressure below 2 h of the
    /// free surface.
    pub l2_2h: f64,
    /// The same against the incompressible `rho0 |g| (H - y)`, H the depth
    /// the mass fills at rest density: it differs from the exact pressure
    /// of the weakly compressible fluid by up to `p / (rho0 c0^2)` (about
    /// 1 % at the bottom of the shipped tanks).
    pub l2_incompressible: f64,
    /// The same below h.
    pub l2_deep: f64,
    /// The same over every particle.
    pub l2_all: f64,
    /// Relative L2 error of the pressure profile: the time-averaged
    /// pressure averaged over each horizontal layer one spacing thick
    /// (every particle; each layer against the exact pressure at its mean
    /// height, weighted by its particles). `l2_all` without the particles'
    /// scatter about their layer.
    pub l2_profile: f64,
    /// The particles' scatter about their layer's pressure: the rms of the
    /// time-averaged pressure less its layer's mean, over the exact
    /// pressure's rms. A scatter that persists through the time average
    /// (DFSPH's: the stiffnesses carried from step to step hold modes that
    /// the pressure gradient barely sees, docs/validation.md).
    pub scatter: f64,
    /// The bottom layer's relative pressure error.
    pub bottom: f64,
    /// Largest |rho - rho_hydrostatic| / rho0 below h of the surface.
    pub density: f64,
    /// Relative growth of the total energy over the undamped part: the
    /// mean of its last quarter of samples against the first quarter's
    /// (negative: it decays).
    pub energy_growth: f64,
    /// Particles outside the tank at the end.
    pub outside: u64,
}

/// Kinetic, potential and internal (Tait, clamped) energy of `s`.
fn energy<const D: usize>(scene: &Scene, masses: &[f64], s: &Snapshot<D>) -> f64 {
    let ph = &scene.physics;
    let rho0 = ph.rest_density;
    let internal = |rho: f64| match ph.eos {
        Some(EosSpec::Tait {
            sound_speed, gamma, ..
        }) if rho > rho0 => {
            let b = rho0 * sound_speed * sound_speed / gamma;
            b / (rho0.powf(gamma) * (gamma - 1.0))
                * (rho.powf(gamma - 1.0) - rho0.powf(gamma - 1.0))
                + b * (1.0 / rho - 1.0 / rho0)
        }
        Some(EosSpec::Linear { stiffness, .. }) if rho > rho0 => {
            // p = k (rho - rho0): u = k (ln(rho/rho0) + rho0/rho - 1).
            stiffness * ((rho / rho0).ln() + rho0 / rho - 1.0)
        }
        // Incompressible (DFSPH) or expanded: no stored energy.
        _ => 0.0,
    };
    (0..s.len())
        .map(|i| {
            let g: f64 = (0..D).map(|k| ph.gravity[k] * s.positions[i][k]).sum();
            masses[i] * (0.5 * s.velocities[i].norm_squared() - g + internal(s.densities[i]))
        })
        .sum()
}

/// The exact hydrostatic pressure at height `y` of a column of the scene's
/// fluid whose weight per unit base area is `weight` (`|g| M / A`, the
/// pressure on the floor): the solution of `dp/dy = -rho(p) |g|` with the
/// scene's equation of state, `p(0) = weight`, zero above the surface.
///
/// With the enthalpy `G(p) = int_0^p dp' / rho(p')`, `G(p(y)) = G(weight) -
/// |g| y`, inverted in closed form for both laws. For an incompressible
/// fluid this is `rho0 |g| (H - y)`; a weakly compressible column is
/// shorter than H by its compression, and its pressure falls faster with
/// height.
#[must_use]
pub fn hydrostatic_pressure(scene: &Scene, weight: f64, y: f64) -> f64 {
    let ph = &scene.physics;
    let (rho0, g) = (ph.rest_density, ph.gravity[1].abs());
    match ph.eos {
        // Incompressible (DFSPH): p = weight - rho0 |g| y.
        None => (weight - rho0 * g * y).max(0.0),
        // rho = rho0 (1 + p / B)^(1/gamma).
        Some(EosSpec::Tait {
            sound_speed, gamma, ..
        }) => {
            let b = rho0 * sound_speed * sound_speed / gamma;
            if gamma == 1.0 {
                // G = B / rho0 ln(1 + p / B).
                let e = b / rho0 * (weight / b).ln_1p() - g * y;
                if e <= 0.0 {
                    0.0
                } else {
                    b * (e * rho0 / b).exp_m1()
                }
            } else {
                // G = B / (rho0 k) ((1 + p / B)^k - 1), k = (gamma - 1) / gamma.
                let k = (gamma - 1.0) / gamma;
                let e = b / (rho0 * k) * ((1.0 + weight / b).powf(k) - 1.0) - g * y;
                if e <= 0.0 {
                    0.0
                } else {
                    b * ((1.0 + e * rho0 * k / b).powf(1.0 / k) - 1.0)
                }
            }
        }
        // rho = rho0 + p / k: G = k ln(1 + p / (k rho0)).
        Some(EosSpec::Linear { stiffness, .. }) => {
            let e = stiffness * (weight / (stiffness * rho0)).ln_1p() - g * y;
            if e <= 0.0 {
                0.0
            } else {
                stiffness * rho0 * (e / stiffness).exp_m1()
            }
        }
    }
}

/// The density of the scene's equation of state at pressure `p` (the
/// unclamped law inverted).
fn density_at(scene: &Scene, p: f64) -> f64 {
    let rho0 = scene.physics.rest_density;
    match scene.physics.eos {
        Some(EosSpec::Tait {
            sound_speed, gamma, ..
        }) => rho0 * (1.0 + p * gamma / (rho0 * sound_speed * sound_speed)).powf(1.0 / gamma),
        Some(EosSpec::Linear { stiffness, .. }) => rho0 + p / stiffness,
        None => rho0,
    }
}

/// Steps `solver` whole steps until its time reaches `t` (the last step
/// may pass it), so that a sample does not shorten the step before it;
/// `after_step(solver, dt)` follows each step.
///
/// `Solver::advance_to` lands on `t` with a shortened step, and a DFSPH
/// step's pressure corrects the density error it starts from in that step
/// (a share that grows as `1 / dt^2`): sampled after landing every 2.5
/// steps (dt 0.75 of the regular), the settled `hydrostatic-2d-dfsph`
/// tank read 1.18 times the hydrostatic pressure at every depth; after
/// whole steps, 0.996 to 1.002 (docs/validation.md). A weakly
/// compressible step's pressure is the state's, which the step length
/// does not change.
fn step_past<const D: usize>(
    solver: &mut dyn Solver<D>,
    t: f64,
    mut after_step: impl FnMut(&dyn Solver<D>, f64) -> Result<(), SolverError>,
) -> Result<(), SolverError> {
    while solver.stats().time < t {
        let dt = solver.step()?.dt;
        after_step(solver, dt)?;
    }
    Ok(())
}

/// Runs the tank `solver` of `scene` (an `inside-box` tank, gravity along
/// -y, optional damping) to its duration, averages each particle's
/// pressure, height and density over the last `window` seconds (every
/// step, weighted by its dt, after whole steps: no step is shortened to
/// land on a sample time), and compares
/// with the exact hydrostatic state of its fluid ([`hydrostatic_pressure`]);
/// "the free surface" is at the depth H the fluid's mass fills at rest
/// density. The energy's trend is sampled 10 times before the window and
/// 20 times in it.
pub fn hydrostatic_error<const D: usize>(
    solver: &mut dyn Solver<D>,
    scene: &Scene,
    window: f64,
) -> Result<Hydrostatic, SolverError> {
    let ph = &scene.physics;
    let (rho0, g, h) = (ph.rest_density, -ph.gravity[1], ph.smoothing_length);
    let SdfSpec::InsideBox { half_extents, .. } = &scene.boundary.geometry else {
        return Err(SolverError::Unsupported(
            "hydrostatic error: the tank must be an inside-box".into(),
        ));
    };
    let base: f64 = (0..D)
        .filter(|&k| k != 1)
        .map(|k| 2.0 * half_extents[k])
        .product();
    let masses = scene.particles::<f64, D>().masses;
    let depth = masses.iter().sum::<f64>() / (rho0 * base);
    // The hydrostatic density of the equation of state at pressure p.
    let end = scene.time.duration;
    let start = (end - window).max(0.0);
    let damped_until = ph.damping.map_or(0.0, |d| d.until).min(start);
    solver.advance_to(damped_until)?;
    // Energy over the undamped part: 10 samples before the window, 20 in it.
    let mut energies = vec![energy(scene, &masses, &solver.snapshot()?)];
    for k in 1..=10 {
        step_past(
            solver,
            damped_until + (start - damped_until) * f64::from(k) / 10.0,
            |_, _| Ok(()),
        )?;
        energies.push(energy(scene, &masses, &solver.snapshot()?));
    }
    let n = solver.len();
    let (mut p, mut y, mut rho) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    // The time average: every step's state weighted by its dt.
    let mut span = 0.0;
    let samples = 20;
    for k in 1..=samples {
        let t = start + (end - start) * f64::from(k) / f64::from(samples);
        let mut last = None;
        step_past(solver, t, |solver, dt| {
            let s = solver.snapshot()?;
            for i in 0..n {
                p[i] += s.pressures[i] * dt;
                y[i] += s.positions[i][1] * dt;
                rho[i] += s.densities[i] * dt;
            }
            span += dt;
            last = Some(s);
            Ok(())
        })?;
        let s = match last {
            Some(s) => s,
            None => solver.snapshot()?,
        };
        energies.push(energy(scene, &masses, &s));
    }
    if span > 0.0 {
        for v in [&mut p, &mut y, &mut rho] {
            v.iter_mut().for_each(|v| *v /= span);
        }
    }
    // The trend: the last quarter's mean against the first quarter's (the
    // settled tank still exchanges potential and internal energy in a
    // small acoustic oscillation, which a max over samples would count).
    let quarter = (energies.len() / 4).max(1);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let growth = (mean(&energies[energies.len() - quarter..]) - mean(&energies[..quarter]))
        / mean(&energies).abs().max(f64::MIN_POSITIVE);
    let weight = rho0 * g * depth;
    let exact = |y: f64| hydrostatic_pressure(scene, weight, y);
    let incompressible = |y: f64| rho0 * g * (depth - y).max(0.0);
    let l2_against = |reference: &dyn Fn(f64) -> f64, keep: &dyn Fn(usize) -> bool| {
        let (num, den) = (0..n).filter(|&i| keep(i)).fold((0.0, 0.0), |(a, b), i| {
            let e = reference(y[i]);
            (a + (p[i] - e).powi(2), b + e * e)
        });
        if den > 0.0 {
            (num / den).sqrt()
        } else {
            f64::NAN
        }
    };
    let l2 = |keep: &dyn Fn(usize) -> bool| l2_against(&exact, keep);
    let deep = |i: usize| y[i] < depth - h;
    let dx = scene.fluid[0].spacing;
    let (l2_profile, scatter) = profile_error(&p, &y, dx, &exact);
    let bottom: Vec<usize> = (0..n).filter(|&i| y[i] < dx).collect();
    let pb = bottom.iter().map(|&i| p[i]).sum::<f64>();
    let pe = bottom.iter().map(|&i| exact(y[i])).sum::<f64>();
    let density = (0..n)
        .filter(|&i| deep(i))
        .map(|i| ((rho[i] - density_at(scene, exact(y[i]))) / rho0).abs())
        .fold(0.0, f64::max);
    Ok(Hydrostatic {
        l2_2h: l2(&|i| y[i] < depth - 2.0 * h),
        l2_incompressible: l2_against(&incompressible, &|i| y[i] < depth - 2.0 * h),
        l2_deep: l2(&deep),
        l2_all: l2(&|_| true),
        l2_profile,
        scatter,
        bottom: (pb - pe) / pe,
        density,
        energy_growth: growth,
        outside: solver.stats().particles_outside,
    })
}

/// The pressure profile's relative L2 error and the particles' scatter
/// about it ([`Hydrostatic::l2_profile`], [`Hydrostatic::scatter`]): `p`
/// and `y` per particle, layers `dx` thick from `y = 0`.
fn profile_error(p: &[f64], y: &[f64], dx: f64, exact: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let layer = |yi: f64| (yi / dx).floor().max(0.0) as usize;
    let layers = y.iter().map(|&yi| layer(yi) + 1).max().unwrap_or(0);
    // Per layer: particles, sum of p, sum of y.
    let mut sums = vec![(0usize, 0.0, 0.0); layers];
    for (&pi, &yi) in p.iter().zip(y) {
        let l = &mut sums[layer(yi)];
        *l = (l.0 + 1, l.1 + pi, l.2 + yi);
    }
    let (mut num, mut den, mut spread) = (0.0, 0.0, 0.0);
    for &(count, sp, sy) in &sums {
        if count > 0 {
            let c = count as f64;
            let e = exact(sy / c);
            num += c * (sp / c - e).powi(2);
        }
    }
    for (&pi, &yi) in p.iter().zip(y) {
        let (count, sp, _) = sums[layer(yi)];
        spread += (pi - sp / count as f64).powi(2);
        den += exact(yi).powi(2);
    }
    if den > 0.0 {
        ((num / den).sqrt(), (spread / den).sqrt())
    } else {
        (f64::NAN, f64::NAN)
    }
}

/// `sum_j W(x_i - x_j) dx^D` over an infinite lattice of spacing `dx`
/// with the scene's density kernel: the summation density of a rest
/// lattice over rho0 (1.0105 for Wendland C2 at h = 2.6 dx in 2D). See
/// [`crate::core::kernels::lattice_sum`]; a block with `volume =
/// "kernel-sum"` divides its masses by it.
pub fn lattice_sum<const D: usize>(scene: &Scene, dx: f64) -> Result<f64, SolverError> {
    use crate::core::kernels::AnyKernel;
    let k = AnyKernel::<f64, D>::new(
        scene.physics.kernels.density,
        scene.physics.smoothing_length,
    )?;
    Ok(crate::core::kernels::lattice_sum(&k, dx))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tank(eos: &str) -> Scene {
        let mut s =
            Scene::from_toml_str(crate::scenes::builtin("hydrostatic-2d").unwrap()).unwrap();
        s.physics.eos = Some(match eos {
            "tait" => EosSpec::Tait {
                sound_speed: 22.0,
                gamma: 7.0,
                clamp_negative: true,
            },
            "tait1" => EosSpec::Tait {
                sound_speed: 22.0,
                gamma: 1.0,
                clamp_negative: true,
            },
            _ => EosSpec::Linear {
                stiffness: 22.0 * 22.0,
                clamp_negative: true,
            },
        });
        s
    }

    /// Contract: the exact pressure solves dp/dy = -rho(p) |g| with the
    /// floor carrying the weight, the column holds the mass that weight
    /// says, and it is zero above its surface.
    #[test]
    fn hydrostatic_pressure_solves_the_compressible_column() {
        for eos in ["tait", "tait1", "linear"] {
            let s = tank(eos);
            let weight = 1000.0 * 9.81 * 0.5;
            assert!((hydrostatic_pressure(&s, weight, 0.0) - weight).abs() < 1e-9 * weight);
            let (mut mass, dy) = (0.0, 1e-5);
            let mut y = 0.0;
            while hydrostatic_pressure(&s, weight, y) > 0.0 {
                let (p0, p1) = (
                    hydrostatic_pressure(&s, weight, y),
                    hydrostatic_pressure(&s, weight, y + dy),
                );
                let pm = hydrostatic_pressure(&s, weight, y + dy / 2.0);
                let slope = (p1 - p0) / dy;
                assert!(
                    p1 == 0.0 || (slope + density_at(&s, pm) * 9.81).abs() < 1e-4 * 9810.0,
                    "{eos}: dp/dy {slope} at y = {y}"
                );
                mass += density_at(&s, pm) * dy;
                y += dy;
            }
            // To the last step of the sum (rho0 dy = 0.01).
            assert!((mass - weight / 9.81).abs() < 0.02, "{eos}: mass {mass}");
            // Shorter than the rest-density depth by its compression.
            assert!(y < 0.5 && y > 0.49, "{eos}: surface at {y}");
            assert_eq!(hydrostatic_pressure(&s, weight, 0.6), 0.0);
        }
    }
}

/// The Taylor-Green vortex's errors at one time, defined as the peer codes
/// define them (PySPH's `taylor_green.py`, Adami et al. 2013).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaylorGreenError {
    /// The time of the snapshot.
    pub time: f64,
    /// `mean |(|v_i| - |v_exact(x_i)|)| / mean |v_exact(x_i)|`.
    pub l1: f64,
    /// `max |v_i| / (U exp(-2 k^2 nu t)) - 1`: the decay of the peak speed
    /// against the exact one.
    pub decay: f64,
}

/// The errors of `snap` against the vortex of built-in `taylor-green-2d`'s
/// kind: the scene's `fluid[0].flow` with its rest density and Morris
/// viscosity. `None` for a scene without that flow or viscosity.
///
/// # Example
/// ```
/// use sph::core::scene::Scene;
/// use sph::core::Solver;
/// let scene = Scene::from_toml_str(sph::scenes::builtin("taylor-green-2d").unwrap()).unwrap();
/// let mut solver = sph::SolverBuilder::new(sph::Backend::Serial, sph::Precision::F64)
///     .build::<2>(&scene)
///     .unwrap();
/// let e = sph::validation::taylor_green_error(&scene, &solver.snapshot().unwrap()).unwrap();
/// assert!(e.l1 < 1e-12 && e.decay.abs() < 1e-3, "the start is the exact flow: {e:?}");
/// ```
#[must_use]
pub fn taylor_green_error(scene: &Scene, snap: &Snapshot<2>) -> Option<TaylorGreenError> {
    use crate::core::scene::{InitialFlow, TaylorGreen, ViscositySpec};
    let Some(InitialFlow::TaylorGreen { speed, period }) = scene.fluid.first()?.flow else {
        return None;
    };
    let ViscositySpec::Morris { nu } = scene.physics.viscosity else {
        return None;
    };
    let tg = TaylorGreen {
        speed,
        period,
        rest_density: scene.physics.rest_density,
        nu,
    };
    let (mut err, mut exact, mut peak) = (0.0, 0.0, 0.0f64);
    for (x, v) in snap.positions.iter().zip(&snap.velocities) {
        let (e, _) = tg.at(x.x, x.y, snap.time);
        let e = e[0].hypot(e[1]);
        err += (v.norm() - e).abs();
        exact += e;
        peak = peak.max(v.norm());
    }
    Some(TaylorGreenError {
        time: snap.time,
        l1: err / exact,
        decay: peak / (speed * tg.decay(snap.time)) - 1.0,
    })
}
