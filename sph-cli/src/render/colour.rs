//! Colour map and its range.

/// The value range mapped onto the colour map.
#[derive(Clone, Copy, Debug)]
pub struct Range {
    /// Maps to the first colour.
    pub lo: f64,
    /// Maps to the last colour.
    pub hi: f64,
}

impl Range {
    /// The 1st to 99th percentile of the finite values, so a few outliers
    /// (a splash, a wall impact) do not wash out the rest.
    pub fn of(values: impl Iterator<Item = f64>) -> Self {
        let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return Self { lo: 0.0, hi: 1.0 };
        }
        v.sort_by(f64::total_cmp);
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        let (lo, hi) = (at(0.01), at(0.99));
        if hi > lo {
            Self { lo, hi }
        } else {
            Self {
                lo: lo - 0.5,
                hi: lo + 0.5,
            }
        }
    }

    /// The colour of `x` (viridis, perceptually uniform).
    pub fn colour(&self, x: f64) -> [u8; 3] {
        let t = ((x - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0);
        let c = colorous::VIRIDIS.eval_continuous(if t.is_finite() { t } else { 0.0 });
        [c.r, c.g, c.b]
    }
}
