//! The Lobovsky et al. (2014) dam break against its experiments: the
//! surge front and the four pressure sensors on the wall facing the column
//! (built-in `dam-break-lobovsky`).
//!
//! Lobovsky, Botia-Vera, Castellana, Mas-Soler & Souto-Iglesias (2014),
//! "Experimental investigation of dynamic pressure loads during dam break",
//! J. Fluids Struct. 48:407-434: H = 0.3 m, a column 0.6 m long released by
//! a fast gate in a tank 1.61 m long; from the repeated experiments, per
//! sensor the median pressure and its 2.5-97.5 % band, `T = t sqrt(g/H)`,
//! `P = p / (rho g H)`.
//!
//! The comparison, stated before it was run:
//! - Front: `Z = (x_front - 0.6 m) / H` ([`surge_front`] with 4
//!   neighbours) at each experimental T in [`FRONT_WINDOW`], the mean of
//!   `|Z - Z_exp| / Z_exp`.
//! - Sensors: the simulated pressure, sampled after every step, filtered by
//!   a centred moving average over [`FILTER_S`] seconds, interpolated to
//!   each experimental T from the first arrival (the first T at which the
//!   median exceeds [`ARRIVAL_P`]) to [`SENSOR_END`]: the share of those
//!   samples inside the band. The first impact peak: the largest filtered
//!   pressure within [`PEAK_WINDOW`] of the arrival, inside the band if it
//!   lies between the largest 2.5 % and the largest 97.5 % level there.

use super::surge_front;
use crate::core::probes::ProbeReading;
use crate::core::scene::Scene;
use crate::core::{Solver, SolverError, has_landed};

/// The column's height H (m).
pub const H: f64 = 0.3;
/// The gate's position: the column's length (m).
pub const GATE: f64 = 0.6;
/// The sensors' heights above the floor (m), on the wall at x = 1.61 m.
pub const SENSOR_HEIGHTS: [f64; 4] = [0.003, 0.015, 0.03, 0.08];
/// The front's comparison window in T.
pub const FRONT_WINDOW: (f64, f64) = (1.0, 2.5);
/// The moving-average filter of the simulated pressure (s): about two
/// periods of the kernel-scale acoustic ringing `2 h / c0` (1.1 ms in the
/// shipped scene).
pub const FILTER_S: f64 = 0.002;
/// The median's level, in `rho g H`, that marks a sensor's first arrival.
pub const ARRIVAL_P: f64 = 0.05;
/// The span in T after the arrival in which the first impact peak lies.
pub const PEAK_WINDOW: f64 = 0.5;
/// The end of the sensors' comparison in T.
pub const SENSOR_END: f64 = 7.0;

/// The experiments' surge front, `(T, Z)`.
pub const FRONT_CSV: &str = include_str!("../../data/lobovsky_2014_h300_surge_front.csv");
/// The experiments' sensors 1 to 4, `T, P_median, P_p025, P_p975`.
pub const SENSOR_CSV: [&str; 4] = [
    include_str!("../../data/lobovsky_2014_h300_pressure_sensor1.csv"),
    include_str!("../../data/lobovsky_2014_h300_pressure_sensor2.csv"),
    include_str!("../../data/lobovsky_2014_h300_pressure_sensor3.csv"),
    include_str!("../../data/lobovsky_2014_h300_pressure_sensor4.csv"),
];

/// One experimental sample of a sensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandPoint {
    /// T.
    pub t: f64,
    /// The median P.
    pub median: f64,
    /// The 2.5 % level.
    pub lo: f64,
    /// The 97.5 % level.
    pub hi: f64,
}

fn rows(text: &str) -> impl Iterator<Item = Vec<f64>> + '_ {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').filter_map(|v| v.trim().parse().ok()).collect())
}

/// The experiments' front, `(T, Z)`.
#[must_use]
pub fn front_data() -> Vec<(f64, f64)> {
    rows(FRONT_CSV)
        .filter(|r| r.len() == 2)
        .map(|r| (r[0], r[1]))
        .collect()
}

/// Sensor `k` (0 to 3) of the experiments.
///
/// # Panics
/// If `k > 3`.
#[must_use]
pub fn sensor_data(k: usize) -> Vec<BandPoint> {
    rows(SENSOR_CSV[k])
        .filter(|r| r.len() == 4)
        .map(|r| BandPoint {
            t: r[0],
            median: r[1],
            lo: r[2],
            hi: r[3],
        })
        .collect()
}

/// What a run of the scene recorded: the front and the four sensors'
/// pressures, in T, Z and P.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// `(T, Z)` after every step up to the end of the front's data.
    pub front: Vec<(f64, f64)>,
    /// `(T, [P; 4])` after every step (step 0 included).
    pub pressures: Vec<(f64, [f64; 4])>,
}

/// Runs `solver` of `scene` (the built-in's probes, in order) to `t_end`
/// T, recording the front while the experiments have one and the sensors
/// after every step.
pub fn record(
    solver: &mut dyn Solver<2>,
    scene: &Scene,
    t_end: f64,
) -> Result<Record, SolverError> {
    let (g, rho) = (-scene.physics.gravity[1], scene.physics.rest_density);
    let scale = (g / H).sqrt();
    let h = scene.physics.smoothing_length;
    let front_end = front_data().last().map_or(0.0, |p| p.0);
    let mut out = Record::default();
    loop {
        let t = solver.time() * scale;
        let readings = solver.probe()?;
        let mut p = [0.0; 4];
        for (k, r) in readings.iter().take(4).enumerate() {
            if let ProbeReading::Pressure { pressure, .. } = r {
                p[k] = pressure / (rho * g * H);
            }
        }
        out.pressures.push((t, p));
        if t <= front_end + 0.05 {
            let x = surge_front(&solver.snapshot()?.positions, h, 4);
            out.front.push((t, (x - GATE) / H));
        }
        if has_landed(solver.time(), t_end / scale, solver.stats().dt) {
            return Ok(out);
        }
        solver.step_at_most(t_end / scale - solver.time())?;
    }
}

/// One sensor against the experiments.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorComparison {
    /// The experiments' first arrival, T.
    pub arrival: f64,
    /// Experimental samples from the arrival to [`SENSOR_END`].
    pub samples: usize,
    /// The share of them at which the filtered pressure lies in the band.
    pub in_band: f64,
    /// The filtered pressure's first impact peak, P.
    pub peak: f64,
    /// The band's range for that peak: the largest 2.5 % and 97.5 % levels
    /// within [`PEAK_WINDOW`] of the arrival.
    pub band_peak: (f64, f64),
    /// The experiments' median peak there.
    pub median_peak: f64,
    /// The simulation's first arrival: the first T at which the filtered
    /// pressure exceeds [`ARRIVAL_P`].
    pub simulated_arrival: f64,
}

impl SensorComparison {
    /// Whether the first impact peak lies inside the band.
    #[must_use]
    pub fn peak_in_band(&self) -> bool {
        (self.band_peak.0..=self.band_peak.1).contains(&self.peak)
    }
}

/// The whole comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The front's mean relative error over [`FRONT_WINDOW`].
    pub front_error: f64,
    /// The sensors, 1 to 4.
    pub sensors: Vec<SensorComparison>,
}

/// `series` (ascending in T) at `t`, linearly; the ends held beyond it.
fn at(series: &[(f64, f64)], t: f64) -> f64 {
    let k = series.partition_point(|p| p.0 < t);
    match (series.get(k.wrapping_sub(1)), series.get(k)) {
        (Some(a), Some(b)) if b.0 > a.0 => a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0),
        (_, Some(b)) => b.1,
        (Some(a), None) => a.1,
        (None, None) => f64::NAN,
    }
}

/// The centred moving average of `series` over `width` (in its own time
/// unit): at each sample, the mean of the samples within `width / 2`.
#[must_use]
pub fn moving_average(series: &[(f64, f64)], width: f64) -> Vec<(f64, f64)> {
    let (mut lo, mut hi, mut sum) = (0, 0, 0.0);
    series
        .iter()
        .map(|&(t, _)| {
            while hi < series.len() && series[hi].0 <= t + 0.5 * width {
                sum += series[hi].1;
                hi += 1;
            }
            while series[lo].0 < t - 0.5 * width {
                sum -= series[lo].1;
                lo += 1;
            }
            (t, sum / (hi - lo) as f64)
        })
        .collect()
}

/// Compares `record` (of a scene under gravity `g`) with the experiments,
/// the pressures filtered over `filter_s` seconds.
#[must_use]
pub fn compare(record: &Record, g: f64, filter_s: f64) -> Comparison {
    let scale = (g / H).sqrt();
    let front: Vec<f64> = front_data()
        .into_iter()
        .filter(|p| (FRONT_WINDOW.0..=FRONT_WINDOW.1).contains(&p.0))
        .map(|(t, z)| (at(&record.front, t) - z).abs() / z)
        .collect();
    let front_error = front.iter().sum::<f64>() / front.len().max(1) as f64;
    let sensors = (0..4)
        .map(|k| {
            let raw: Vec<(f64, f64)> = record.pressures.iter().map(|(t, p)| (*t, p[k])).collect();
            let filtered = moving_average(&raw, filter_s * scale);
            let data = sensor_data(k);
            let arrival = data
                .iter()
                .find(|p| p.median > ARRIVAL_P)
                .map_or(f64::NAN, |p| p.t);
            let window: Vec<&BandPoint> = data
                .iter()
                .filter(|p| p.t >= arrival && p.t <= SENSOR_END)
                .collect();
            let inside = window
                .iter()
                .filter(|p| (p.lo..=p.hi).contains(&at(&filtered, p.t)))
                .count();
            let first: Vec<&&BandPoint> = window
                .iter()
                .filter(|p| p.t <= arrival + PEAK_WINDOW)
                .collect();
            let max = |f: &dyn Fn(&BandPoint) -> f64| {
                first.iter().map(|p| f(p)).fold(f64::NEG_INFINITY, f64::max)
            };
            let peak = filtered
                .iter()
                .filter(|p| p.0 >= arrival && p.0 <= arrival + PEAK_WINDOW)
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            let simulated_arrival = filtered
                .iter()
                .find(|p| p.1 > ARRIVAL_P)
                .map_or(f64::NAN, |p| p.0);
            SensorComparison {
                arrival,
                simulated_arrival,
                samples: window.len(),
                in_band: inside as f64 / window.len().max(1) as f64,
                peak,
                band_peak: (max(&|p| p.lo), max(&|p| p.hi)),
                median_peak: max(&|p| p.median),
            }
        })
        .collect();
    Comparison {
        front_error,
        sensors,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_data_loads_whole() {
        assert!(front_data().len() > 100);
        for k in 0..4 {
            let d = sensor_data(k);
            assert_eq!(d.len(), 5001, "sensor {k}");
            assert!(d.iter().all(|p| p.lo <= p.median && p.median <= p.hi));
        }
    }

    #[test]
    fn the_moving_average_keeps_a_line_and_flattens_a_zigzag() {
        let line: Vec<(f64, f64)> = (0..100).map(|k| (f64::from(k), f64::from(k))).collect();
        let m = moving_average(&line, 4.0);
        assert!((m[50].1 - 50.0).abs() < 1e-12);
        let zigzag: Vec<(f64, f64)> = (0..100)
            .map(|k| (f64::from(k), if k % 2 == 0 { 1.0 } else { -1.0 }))
            .collect();
        // Three samples in the window: +-1 averages to a third.
        assert!((moving_average(&zigzag, 3.5)[50].1 + 1.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_record_on_the_median_is_inside_the_band() {
        // The experiments' own median, as a record: every sample in the
        // band, the peak the median's.
        let data: Vec<Vec<BandPoint>> = (0..4).map(sensor_data).collect();
        let record = Record {
            front: front_data(),
            pressures: (0..data[0].len())
                .map(|i| (data[0][i].t, std::array::from_fn(|k| data[k][i].median)))
                .collect(),
        };
        let c = compare(&record, 9.81, 0.0);
        assert!(c.front_error < 1e-12);
        for s in &c.sensors {
            assert!(s.in_band > 0.999, "{s:?}");
            assert!(s.peak_in_band(), "{s:?}");
        }
    }
}
