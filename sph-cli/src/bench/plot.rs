//! The bench's two plots.

use super::{SizePoint, StepPoint};
use crate::chart::{Series, chart};

/// Groups `(label, point)` pairs into line series, in first-seen order.
fn group(items: impl Iterator<Item = (String, (f64, f64))>) -> Vec<Series> {
    let mut series: Vec<Series> = Vec::new();
    for (label, point) in items {
        match series.iter_mut().find(|s| s.label == label) {
            Some(s) => s.points.push(point),
            None => series.push(Series::line(label, vec![point])),
        }
    }
    series
}

/// log10(ms per step) against log10(particles), one line per scene and
/// backend.
pub fn particles(sizes: &[SizePoint]) -> String {
    let series = group(sizes.iter().map(|p| {
        (
            format!("{} {}", p.scene, p.backend),
            ((p.particles as f64).log10(), p.ms_per_step().log10()),
        )
    }));
    chart(
        "time per step against particles",
        "log10 particles",
        "log10 ms per step",
        &series,
    )
}

/// Wall time (building included) against steps.
pub fn steps(points: &[StepPoint]) -> String {
    let series = group(points.iter().map(|p| {
        (
            format!("{} {} ({} particles)", p.scene, p.backend, p.particles),
            (p.steps as f64, p.wall_s),
        )
    }));
    chart("wall time against steps", "steps", "wall time (s)", &series)
}
