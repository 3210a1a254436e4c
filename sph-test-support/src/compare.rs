//! Differences between two snapshots of the same particles.

use sph_core::Snapshot;

/// Largest position difference in units of `h`, and largest relative
/// density difference, between two snapshots of the same particles.
#[must_use]
pub fn differences<const D: usize>(a: &Snapshot<D>, b: &Snapshot<D>, h: f64) -> (f64, f64) {
    let dx = (0..a.len())
        .map(|k| (a.positions[k] - b.positions[k]).norm())
        .fold(0.0, f64::max)
        / h;
    let drho = (0..a.len())
        .map(|k| ((a.densities[k] - b.densities[k]) / a.densities[k]).abs())
        .fold(0.0, f64::max);
    (dx, drho)
}

/// Every position, velocity, density and pressure and the time as bits
/// (`f64::to_bits`), so that even -0.0 against 0.0 differs.
#[must_use]
pub fn bits<const D: usize>(s: &Snapshot<D>) -> Vec<u64> {
    let mut out = Vec::new();
    for k in 0..s.len() {
        out.extend(
            s.positions[k]
                .iter()
                .chain(s.velocities[k].iter())
                .map(|v| v.to_bits()),
        );
        out.push(s.densities[k].to_bits());
        out.push(s.pressures[k].to_bits());
    }
    out.push(s.time.to_bits());
    out
}
