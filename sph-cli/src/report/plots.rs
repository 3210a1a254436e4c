//! The report's plots: error against wall time with the Pareto front,
//! error against resolution with the fitted order, throughput against
//! particles.

use super::Outcome;
use crate::chart::{Series, chart};

/// Scenes in first-seen order.
pub fn scenes(outcomes: &[Outcome]) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for o in outcomes {
        if !v.contains(&o.scene) {
            v.push(o.scene.clone());
        }
    }
    v
}

/// The runs of `scene` not dominated in (wall time, error), by wall time.
pub fn pareto<'a>(outcomes: &'a [Outcome], scene: &str) -> Vec<&'a Outcome> {
    let runs: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.scene == scene && o.error.is_some_and(f64::is_finite))
        .collect();
    let err = |o: &Outcome| o.error.unwrap_or(f64::INFINITY);
    let mut front: Vec<&Outcome> = runs
        .iter()
        .copied()
        .filter(|o| {
            !runs.iter().any(|p| {
                p.wall_s <= o.wall_s && err(p) <= err(o) && (p.wall_s < o.wall_s || err(p) < err(o))
            })
        })
        .collect();
    front.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    front
}

/// The runs of the resolution sweep (baseline included) of `scene`.
pub fn resolution_runs<'a>(outcomes: &'a [Outcome], scene: &str) -> Vec<&'a Outcome> {
    let mut v: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.scene == scene && (o.factor == "resolution" || o.factor == "baseline"))
        .collect();
    v.sort_by(|a, b| a.dx.total_cmp(&b.dx));
    v
}

/// The order p of `error ~ dx^p` over the resolution runs.
pub fn order(outcomes: &[Outcome], scene: &str) -> Option<f64> {
    let pts: Vec<(f64, f64)> = resolution_runs(outcomes, scene)
        .iter()
        .filter_map(|o| o.error.filter(|e| *e > 0.0).map(|e| (o.dx.ln(), e.ln())))
        .collect();
    crate::bench::fit(&pts).map(|(slope, _)| slope)
}

pub fn error_vs_wall(outcomes: &[Outcome]) -> String {
    let mut series = Vec::new();
    for scene in scenes(outcomes) {
        let pts: Vec<(f64, f64)> = outcomes
            .iter()
            .filter(|o| o.scene == scene)
            .filter_map(|o| o.error.map(|e| (o.wall_s.log10(), e.log10())))
            .collect();
        series.push(Series::points(format!("{scene} runs"), pts));
        let front: Vec<(f64, f64)> = pareto(outcomes, &scene)
            .iter()
            .filter_map(|o| o.error.map(|e| (o.wall_s.log10(), e.log10())))
            .collect();
        series.push(Series::line(format!("{scene} Pareto front"), front));
    }
    chart(
        "error against wall time",
        "log10 wall time (s)",
        "log10 relative error",
        &series,
    )
}

pub fn error_vs_resolution(outcomes: &[Outcome]) -> String {
    let series: Vec<Series> = scenes(outcomes)
        .into_iter()
        .map(|scene| {
            let pts = resolution_runs(outcomes, &scene)
                .iter()
                .filter_map(|o| o.error.map(|e| (o.dx.log10(), e.log10())))
                .collect();
            let p = order(outcomes, &scene).map_or("-".into(), |p| format!("{p:.2}"));
            Series::line(format!("{scene} (order {p})"), pts)
        })
        .collect();
    chart(
        "error against resolution",
        "log10 spacing dx (m)",
        "log10 relative error",
        &series,
    )
}

pub fn throughput_vs_particles(outcomes: &[Outcome]) -> String {
    let mut series = Vec::new();
    for scene in scenes(outcomes) {
        let pts = resolution_runs(outcomes, &scene)
            .iter()
            .filter(|o| o.steps > 0)
            .map(|o| ((o.particles as f64).log10(), o.throughput().log10()))
            .collect();
        series.push(Series::line(format!("{scene} rayon f64"), pts));
        let others: Vec<(f64, f64)> = outcomes
            .iter()
            .filter(|o| o.scene == scene && (o.factor == "backend" || o.factor == "precision"))
            .filter(|o| o.steps > 0)
            .map(|o| ((o.particles as f64).log10(), o.throughput().log10()))
            .collect();
        series.push(Series::points(
            format!("{scene} other backends, f32"),
            others,
        ));
    }
    chart(
        "throughput against particles",
        "log10 particles",
        "log10 particle-steps/s",
        &series,
    )
}

#[cfg(test)]
mod tests {
    use super::{order, pareto};
    use crate::report::Outcome;

    fn run(label: &str, factor: &'static str, dx: f64, wall_s: f64, error: Option<f64>) -> Outcome {
        Outcome {
            scene: "s".into(),
            factor,
            label: label.into(),
            backend: "rayon".into(),
            precision: "f64",
            kernel: "k".into(),
            time_step: "cfl".into(),
            particles: 100,
            dx,
            steps: 10,
            wall_s,
            sim_s: 1.0,
            error,
            detail: String::new(),
            plots: Vec::new(),
        }
    }

    #[test]
    fn pareto_keeps_the_undominated_runs_by_wall_time() {
        let runs = vec![
            run("slow and bad", "kernel", 0.1, 3.0, Some(0.3)),
            run("fast", "baseline", 0.1, 1.0, Some(0.2)),
            run("accurate", "resolution", 0.05, 4.0, Some(0.05)),
            run("middle", "time step", 0.1, 2.0, Some(0.1)),
            run("failed", "time step", 0.1, 0.5, None),
            run("tied but slower", "precision", 0.1, 2.5, Some(0.1)),
        ];
        let labels: Vec<&str> = pareto(&runs, "s")
            .iter()
            .map(|o| o.label.as_str())
            .collect();
        assert_eq!(labels, ["fast", "middle", "accurate"]);
    }

    #[test]
    fn order_is_the_log_log_slope_over_the_resolution_runs() {
        // error = 3 dx^2 on the resolution sweep; another factor is ignored.
        let runs: Vec<Outcome> = [0.1, 0.05, 0.025]
            .iter()
            .map(|&dx| run("r", "resolution", dx, 1.0, Some(3.0 * dx * dx)))
            .chain(std::iter::once(run("k", "kernel", 0.2, 1.0, Some(1.0))))
            .collect();
        let p = order(&runs, "s").unwrap();
        assert!((p - 2.0).abs() < 1e-12, "{p}");
    }
}
