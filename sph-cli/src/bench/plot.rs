//! The bench's SVG line charts (plotters).

use super::{SizePoint, StepPoint};
use plotters::prelude::*;

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// A chart of `series` (label, points) with the given axes; log axes take
/// log10 of the data and label it so.
fn chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 480)).into_drawing_area();
        let all: Vec<(f64, f64)> = series.iter().flat_map(|(_, p)| p.iter().copied()).collect();
        let span = |f: fn(&(f64, f64)) -> f64| {
            let lo = all.iter().map(f).fold(f64::INFINITY, f64::min);
            let hi = all.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
            if lo.is_finite() && hi.is_finite() && hi > lo {
                let pad = 0.05 * (hi - lo);
                (lo - pad)..(hi + pad)
            } else {
                0.0..1.0
            }
        };
        let drawn = (|| -> Result<(), Box<dyn std::error::Error>> {
            root.fill(&WHITE)?;
            let mut c = ChartBuilder::on(&root)
                .caption(title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(span(|p| p.0), span(|p| p.1))?;
            c.configure_mesh().x_desc(x_label).y_desc(y_label).draw()?;
            for (k, (label, pts)) in series.iter().enumerate() {
                let colour = COLOURS[k % COLOURS.len()];
                c.draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))?
                    .label(label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
                c.draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
            }
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
            root.present()?;
            Ok(())
        })();
        if let Err(e) = drawn {
            drop(root);
            return format!(
                "<svg xmlns=\"http://www.w3.org/2000/svg\"><text x=\"10\" y=\"20\">plot failed: {e}</text></svg>"
            );
        }
    }
    svg
}

/// log10(ms per step) against log10(particles), one line per scene and
/// backend.
pub fn particles(sizes: &[SizePoint]) -> String {
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for p in sizes {
        let label = format!("{} {}", p.scene, p.backend);
        let point = ((p.particles as f64).log10(), p.ms_per_step().log10());
        match series.iter_mut().find(|(l, _)| *l == label) {
            Some((_, v)) => v.push(point),
            None => series.push((label, vec![point])),
        }
    }
    chart(
        "time per step against particles",
        "log10 particles",
        "log10 ms per step",
        &series,
    )
}

/// Wall time (building included) against steps.
pub fn steps(points: &[StepPoint]) -> String {
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for p in points {
        let label = format!("{} {} ({} particles)", p.scene, p.backend, p.particles);
        let point = (p.steps as f64, p.wall_s);
        match series.iter_mut().find(|(l, _)| *l == label) {
            Some((_, v)) => v.push(point),
            None => series.push((label, vec![point])),
        }
    }
    chart("wall time against steps", "steps", "wall time (s)", &series)
}
