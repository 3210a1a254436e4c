//! Probes resolved for a solver: the points each backend samples and how
//! their sums become readings.
//!
//! A backend computes, at every point of [`Probes::points`], the
//! [`PointSums`] of the fluid particles within the kernel support (the
//! density kernel), in the state between two steps; [`Probes::readings`]
//! turns them into one [`ProbeReading`] per probe, the same on every
//! backend.
//!
//! - A pressure sensor's point gets `p = sum V_j W_j (p_j + rho_j g . (x -
//!   x_j)) / sum V_j W_j`, with `V_j = m_j / rho_j`: Shepard's normalised
//!   interpolation of the particles' pressures, each carried to the
//!   sensor's height by the hydrostatic head (Adami, Hu & Adams 2012, eq.
//!   27, the pressure of a wall at rest). Without that head, a sensor on a
//!   floor under still water reads the pressure a few tenths of a support
//!   above it. The covered fraction `sum V_j W_j` is about 1 inside the
//!   fluid and about 1/2 on a flat wall; where it is 0 the pressure is 0.
//! - A height gauge samples the fraction at points every
//!   [`GAUGE_SPACING`] supports along its line. Its height is where the
//!   fraction, going up from the first point at which it reaches 1/2, falls
//!   below 1/2 again (linear between the two points), so a wall at the
//!   gauge's foot (fraction about 1/2 there) and drops above the surface do
//!   not count; 0 where the fraction never reaches 1/2, the gauge's length
//!   where it never falls below it.

use crate::scene::ProbeSpec;
use nalgebra::SVector;

/// The spacing of a height gauge's points, in kernel supports.
pub const GAUGE_SPACING: f64 = 0.125;

/// The most points one height gauge samples.
pub const MAX_GAUGE_POINTS: usize = 4096;

/// The fraction at which a height gauge finds the free surface.
pub const SURFACE_FRACTION: f64 = 0.5;

/// What a probe measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProbeKind {
    /// Pressure at a point, Pa.
    Pressure,
    /// The free surface's height along a line, m.
    Height {
        /// The line's length.
        length: f64,
    },
}

/// One probe: its name, kind, position and its points' range in
/// [`Probes::points`].
#[derive(Clone, Debug, PartialEq)]
pub struct Probe<const D: usize> {
    /// Its name (its CSV column).
    pub name: String,
    /// What it measures.
    pub kind: ProbeKind,
    /// The sensor's point, or the gauge's foot.
    pub position: SVector<f64, D>,
    /// Its first point in [`Probes::points`].
    pub first: usize,
    /// How many points it samples (1 for a sensor).
    pub count: usize,
}

/// A probe's reading at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProbeReading {
    /// A pressure sensor's.
    Pressure {
        /// The pressure, Pa (0 where no fluid covers the point).
        pressure: f64,
        /// The covered fraction `sum V_j W_j`.
        fraction: f64,
    },
    /// A height gauge's: the surface's height above the foot, m.
    Height {
        /// The height.
        height: f64,
    },
}

/// The sums a backend computes at one point: `volume = sum_j V_j W_j` and
/// `pressure = sum_j V_j W_j (p_j + rho_j g . (x - x_j))`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointSums {
    /// The covered fraction.
    pub volume: f64,
    /// The volume-weighted pressure, hydrostatic head included.
    pub pressure: f64,
}

/// The probes of a model: each probe, every point, the direction up.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Probes<const D: usize> {
    probes: Vec<Probe<D>>,
    points: Vec<SVector<f64, D>>,
}

impl<const D: usize> Probes<D> {
    /// The probes of a validated scene's `specs`, with kernel support `h`
    /// and gravity `gravity` (a height gauge points against it; validation
    /// refuses a gauge without gravity).
    #[must_use]
    pub fn new(specs: &[ProbeSpec], h: f64, gravity: &SVector<f64, D>) -> Self {
        let mut out = Self::default();
        for spec in specs {
            let position = SVector::<f64, D>::from_fn(|k, _| spec.position()[k]);
            let first = out.points.len();
            let kind = match *spec {
                ProbeSpec::Pressure { .. } => {
                    out.points.push(position);
                    ProbeKind::Pressure
                }
                ProbeSpec::Height { length, .. } => {
                    let count = gauge_points(length, h);
                    let step = length / (count - 1) as f64;
                    let up = -gravity.normalize();
                    out.points
                        .extend((0..count).map(|k| position + up * (step * k as f64)));
                    ProbeKind::Height { length }
                }
            };
            out.probes.push(Probe {
                name: spec.name().to_owned(),
                kind,
                position,
                first,
                count: out.points.len() - first,
            });
        }
        out
    }

    /// The probes, in the scene's order.
    #[must_use]
    pub fn probes(&self) -> &[Probe<D>] {
        &self.probes
    }

    /// Every point to sample, probe after probe.
    #[must_use]
    pub fn points(&self) -> &[SVector<f64, D>] {
        &self.points
    }

    /// Whether there are no probes.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.probes.is_empty()
    }

    /// One reading per probe from the sums at [`points`](Self::points).
    ///
    /// # Panics
    /// If `sums` does not have one entry per point.
    #[must_use]
    pub fn readings(&self, sums: &[PointSums]) -> Vec<ProbeReading> {
        assert_eq!(sums.len(), self.points.len(), "one sum per probe point");
        self.probes
            .iter()
            .map(|p| {
                let s = &sums[p.first..p.first + p.count];
                match p.kind {
                    ProbeKind::Pressure => ProbeReading::Pressure {
                        pressure: if s[0].volume > 0.0 {
                            s[0].pressure / s[0].volume
                        } else {
                            0.0
                        },
                        fraction: s[0].volume,
                    },
                    ProbeKind::Height { length } => {
                        let fractions: Vec<f64> = s.iter().map(|s| s.volume).collect();
                        ProbeReading::Height {
                            height: surface_height(&fractions, length),
                        }
                    }
                }
            })
            .collect()
    }
}

/// The points a gauge of `length` samples with support `h`: one every
/// [`GAUGE_SPACING`] supports, both ends included (at least 2).
#[must_use]
pub fn gauge_points(length: f64, h: f64) -> usize {
    ((length / (GAUGE_SPACING * h)).ceil() as usize + 1).max(2)
}

/// The height, along a line of `length` sampled at equally spaced
/// `fractions` (both ends included), where the fraction falls below
/// [`SURFACE_FRACTION`] above the first point at which it reaches it.
///
/// # Example
/// ```
/// use sph_core::probes::surface_height;
/// // A wall at the foot (1/2), water to 0.25, a drop at 0.5.
/// let f = [0.5, 1.0, 1.0, 0.0, 0.0, 0.6, 0.0, 0.0, 0.0];
/// assert!((surface_height(&f, 0.8) - 0.25).abs() < 1e-12);
/// assert_eq!(surface_height(&[0.0, 0.2], 1.0), 0.0);
/// assert_eq!(surface_height(&[1.0, 0.9], 1.0), 1.0);
/// ```
#[must_use]
pub fn surface_height(fractions: &[f64], length: f64) -> f64 {
    let Some(start) = fractions.iter().position(|&f| f >= SURFACE_FRACTION) else {
        return 0.0;
    };
    let step = length / (fractions.len().max(2) - 1) as f64;
    for k in start + 1..fractions.len() {
        let (a, b) = (fractions[k - 1], fractions[k]);
        if b < SURFACE_FRACTION {
            let s = (a - SURFACE_FRACTION) / (a - b);
            return step * ((k - 1) as f64 + s);
        }
    }
    length
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn specs() -> Vec<ProbeSpec> {
        vec![
            ProbeSpec::Pressure {
                name: "P".into(),
                position: vec![1.0, 0.0],
            },
            ProbeSpec::Height {
                name: "H".into(),
                position: vec![0.5, 0.0],
                length: 1.0,
            },
        ]
    }

    #[test]
    fn a_gauge_points_against_gravity_every_eighth_support() {
        let p = Probes::new(&specs(), 0.1, &Vector2::new(0.0, -9.81));
        assert_eq!(p.probes()[0].count, 1);
        let g = &p.probes()[1];
        assert_eq!((g.first, g.count), (1, 81));
        assert!((p.points()[81] - Vector2::new(0.5, 1.0)).norm() < 1e-12);
        assert!((p.points()[2] - Vector2::new(0.5, 0.0125)).norm() < 1e-12);
    }

    #[test]
    fn a_sensor_reads_the_shepard_pressure_and_zero_when_dry() {
        let p = Probes::new(&specs()[..1], 0.1, &Vector2::new(0.0, -9.81));
        let wet = p.readings(&[PointSums {
            volume: 0.5,
            pressure: 500.0,
        }]);
        assert_eq!(
            wet[0],
            ProbeReading::Pressure {
                pressure: 1000.0,
                fraction: 0.5
            }
        );
        let dry = p.readings(&[PointSums::default()]);
        assert_eq!(
            dry[0],
            ProbeReading::Pressure {
                pressure: 0.0,
                fraction: 0.0
            }
        );
    }
}
