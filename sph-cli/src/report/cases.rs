//! The report's exact-flow and experimental cases besides the dam break
//! and the tank: the Taylor-Green vortex, Poiseuille flow and the Lobovsky
//! dam break, each measured by the error its peers use, with the
//! baseline's plots (the profiles against the series, each sensor over
//! the experiments' median and band).

use crate::chart::{Series, chart};
use sph::core::geometry::SdfSpec;
use sph::core::scene::{Scene, ViscositySpec};
use sph::core::{Solver, SolverError};
use sph::validation::{channel, lobovsky};

/// A case's measurement: its error, what the error is made of, and the
/// plots (file name, SVG) where they were asked for.
#[derive(Debug, Default)]
pub struct Measured {
    /// The error.
    pub error: f64,
    /// Its parts.
    pub detail: String,
    /// The plots.
    pub plots: Vec<(String, String)>,
}

fn unsupported(what: &str) -> SolverError {
    SolverError::Unsupported(what.to_owned())
}

/// The vortex's L1 error of the speed at the scene's end
/// (`sph::validation::taylor_green_error`).
pub fn taylor_green(solver: &mut dyn Solver<2>, scene: &Scene) -> Result<Measured, SolverError> {
    solver.advance_to(scene.time.duration)?;
    let snap = solver.snapshot()?;
    let e = sph::validation::taylor_green_error(scene, &snap)
        .ok_or_else(|| unsupported("the Taylor-Green error: the scene has no taylor-green flow"))?;
    Ok(Measured {
        error: e.l1,
        detail: format!(
            "L1 of the speed {:.2} % at t = {:.2} s, the peak's decay {:+.2} %",
            100.0 * e.l1,
            e.time,
            100.0 * e.decay
        ),
        plots: Vec::new(),
    })
}

/// Poiseuille flow's L-infinity error of the velocity against the series,
/// over the steady peak, at a tenth of the scene's duration (start-up) and
/// at its end; with `plot`, the profiles against the series.
pub fn poiseuille(
    solver: &mut dyn Solver<2>,
    scene: &Scene,
    plot: bool,
) -> Result<Measured, SolverError> {
    let force = scene.physics.gravity[0];
    let ViscositySpec::Morris { nu } = scene.physics.viscosity else {
        return Err(unsupported(
            "the Poiseuille error: the scene has no Morris viscosity",
        ));
    };
    let SdfSpec::InsideBox {
        center,
        half_extents,
    } = &scene.boundary.geometry
    else {
        return Err(unsupported(
            "the Poiseuille error: the channel must be an inside-box",
        ));
    };
    let (floor, width) = (center[1] - half_extents[1], 2.0 * half_extents[1]);
    let peak = force * width * width / (8.0 * nu);
    let end = scene.time.duration;
    let mut errors = Vec::new();
    let mut series = Vec::new();
    for t in [0.1 * end, end] {
        solver.advance_to(t)?;
        let snap = solver.snapshot()?;
        let now = solver.time();
        let exact = |y: f64| channel::poiseuille(force, nu, width, y - floor, now);
        let e = snap
            .positions
            .iter()
            .zip(&snap.velocities)
            .map(|(x, v)| (v.x - exact(x.y)).abs())
            .fold(0.0, f64::max)
            / peak;
        errors.push((now, e));
        if plot {
            let pts = snap
                .positions
                .iter()
                .zip(&snap.velocities)
                .map(|(x, v)| (v.x / peak, (x.y - floor) / width))
                .collect();
            series.push(Series::points(format!("SPH at t = {now:.2} s"), pts));
            let line = (0..=100)
                .map(|k| {
                    let y = floor + width * f64::from(k) / 100.0;
                    (exact(y) / peak, (y - floor) / width)
                })
                .collect();
            series.push(Series::line(format!("series at t = {now:.2} s"), line));
        }
    }
    let plots = if plot {
        vec![(
            "poiseuille_profiles.svg".to_owned(),
            chart(
                "Poiseuille flow: velocity profiles against the series",
                "u / U (U the steady peak)",
                "y / L",
                &series,
            ),
        )]
    } else {
        Vec::new()
    };
    let parts: Vec<String> = errors
        .iter()
        .map(|(t, e)| format!("{:.3} % at t = {t:.2} s", 100.0 * e))
        .collect();
    Ok(Measured {
        error: errors.iter().map(|(_, e)| *e).fold(0.0, f64::max),
        detail: format!("L-inf of the velocity over U: {}", parts.join(", ")),
        plots,
    })
}

/// The Lobovsky dam break against the experiments
/// (`sph::validation::lobovsky`): the error is the share of the sensors'
/// samples outside the experiments' band, averaged over the four; the
/// front's error and each sensor's figures in the detail; with `plot`,
/// each sensor's filtered pressure over the experiments' median and band.
pub fn lobovsky(
    solver: &mut dyn Solver<2>,
    scene: &Scene,
    plot: bool,
) -> Result<Measured, SolverError> {
    let record = lobovsky::record(solver, scene, lobovsky::SENSOR_END)?;
    let g = -scene.physics.gravity[1];
    let c = lobovsky::compare(&record, g, lobovsky::FILTER_S);
    let outside =
        c.sensors.iter().map(|s| 1.0 - s.in_band).sum::<f64>() / c.sensors.len().max(1) as f64;
    let sensors: Vec<String> = c
        .sensors
        .iter()
        .enumerate()
        .map(|(k, s)| {
            format!(
                "sensor {} {:.0} % in the band, first peak {:.2} (band {:.2}-{:.2})",
                k + 1,
                100.0 * s.in_band,
                s.peak,
                s.band_peak.0,
                s.band_peak.1
            )
        })
        .collect();
    let mut plots = Vec::new();
    if plot {
        let scale = (g / lobovsky::H).sqrt();
        for k in 0..4 {
            let raw: Vec<(f64, f64)> = record.pressures.iter().map(|(t, p)| (*t, p[k])).collect();
            let filtered: Vec<(f64, f64)> =
                lobovsky::moving_average(&raw, lobovsky::FILTER_S * scale)
                    .into_iter()
                    .filter(|p| p.0 >= 1.5)
                    .collect();
            // At most about 2000 points a line.
            let every = (filtered.len() / 2000).max(1);
            let filtered = filtered.into_iter().step_by(every).collect();
            let data = lobovsky::sensor_data(k);
            let band = |f: fn(&lobovsky::BandPoint) -> f64| -> Vec<(f64, f64)> {
                data.iter()
                    .filter(|p| p.t >= 1.5)
                    .step_by(4)
                    .map(|p| (p.t, f(p)))
                    .collect()
            };
            let series = vec![
                Series::line("SPH, 2 ms moving average", filtered),
                Series::line("experiments' median", band(|p| p.median)),
                Series::line("2.5 %", band(|p| p.lo)),
                Series::line("97.5 %", band(|p| p.hi)),
            ];
            plots.push((
                format!("lobovsky_sensor{}.svg", k + 1),
                chart(
                    &format!(
                        "Lobovsky et al. (2014), sensor {} ({} mm up the far wall)",
                        k + 1,
                        1000.0 * lobovsky::SENSOR_HEIGHTS[k]
                    ),
                    "T = t sqrt(g / H)",
                    "P = p / (rho g H)",
                    &series,
                ),
            ));
        }
    }
    Ok(Measured {
        error: outside,
        detail: format!(
            "samples outside the band; front {:.1} % over T 1-2.5; {}",
            100.0 * c.front_error,
            sensors.join("; ")
        ),
        plots,
    })
}
