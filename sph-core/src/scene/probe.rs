//! Probes of a scene (`[[probe]]`): pressure sensors and height gauges,
//! sampled as the run goes ([`crate::probes`] evaluates them).

use serde::{Deserialize, Serialize};

/// The most probes a scene may have.
pub const MAX_PROBES: usize = 256;

/// One probe (`[[probe]]`), by `kind`:
///
/// ```toml
/// [[probe]]
/// name = "P1"
/// kind = "pressure"
/// position = [1.61, 0.003]
///
/// [[probe]]
/// name = "H1"
/// kind = "height"
/// position = [0.3, 0.0]   # the gauge's foot
/// length = 0.4            # up, against gravity
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ProbeSpec {
    /// A pressure sensor at a point, usually on a wall: the fluid's
    /// pressure interpolated there with Shepard normalisation, corrected
    /// for the hydrostatic head between each particle and the point (the
    /// wall pressure of Adami, Hu & Adams 2012, eq. 27, for a wall at
    /// rest), zero where no fluid covers it; the covered fraction is
    /// written beside it.
    Pressure {
        /// The probe's name: its column in `probes.csv` (letters, digits,
        /// `_`, `-`, `.`).
        name: String,
        /// Where it is, m (one entry per axis).
        position: Vec<f64>,
    },
    /// A height gauge: a line from `position` up (against gravity) of
    /// `length`; it reads the height above `position` at which the
    /// interpolated fluid fraction falls to one half.
    Height {
        /// The probe's name, as for a pressure sensor.
        name: String,
        /// The gauge's foot, m.
        position: Vec<f64>,
        /// The gauge's length, m, > 0.
        length: f64,
    },
}

impl ProbeSpec {
    /// The probe's name.
    #[must_use]
    pub fn name(&self) -> &str {
        match self {
            ProbeSpec::Pressure { name, .. } | ProbeSpec::Height { name, .. } => name,
        }
    }

    /// The probe's position (a gauge's foot).
    #[must_use]
    pub fn position(&self) -> &[f64] {
        match self {
            ProbeSpec::Pressure { position, .. } | ProbeSpec::Height { position, .. } => position,
        }
    }

    /// The kind's name, as the scene spells it.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            ProbeSpec::Pressure { .. } => "pressure",
            ProbeSpec::Height { .. } => "height",
        }
    }
}

/// Whether `name` may name a probe: non-empty, at most 64 characters of
/// letters, digits, `_`, `-` and `.`, so that it is one CSV column as it
/// stands.
#[must_use]
pub fn valid_probe_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}
