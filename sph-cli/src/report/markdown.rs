//! report.md: conclusions first, then the machine and commit, then every
//! run's figures.

use super::Outcome;
use super::plots::{order, pareto, scenes};
use std::fmt::Write as _;

/// Where and how the report was made.
pub struct Context {
    /// CPU, cores, OS.
    pub machine: String,
    /// Git commit.
    pub commit: String,
    /// The GPU adapter, if one was used.
    pub gpu: Option<String>,
    /// `--quick`.
    pub quick: bool,
    /// Wall time of the whole report (s).
    pub total_s: f64,
}

fn pct(e: Option<f64>) -> String {
    e.map_or("-".into(), |e| format!("{:.2} %", 100.0 * e))
}

fn find<'a>(outcomes: &'a [Outcome], scene: &str, label: &str) -> Option<&'a Outcome> {
    outcomes
        .iter()
        .find(|o| o.scene == scene && o.label == label)
}

/// Sentences on what is fastest at what error, per scene.
fn conclusions(outcomes: &[Outcome]) -> String {
    let mut md = String::new();
    for scene in scenes(outcomes) {
        let front = pareto(outcomes, &scene);
        let (Some(fast), Some(best)) = (front.first(), front.last()) else {
            let _ = writeln!(md, "- **{scene}**: no run finished with an error measure.");
            continue;
        };
        let names: Vec<String> = front
            .iter()
            .map(|o| format!("{} ({:.2} s, {})", o.label, o.wall_s, pct(o.error)))
            .collect();
        let _ = write!(
            md,
            "- **{scene}**: fastest on the Pareto front: {} at {} in {:.2} s; most accurate: {} at {} in {:.2} s ({:.1}x the time). Pareto front: {}.",
            fast.label,
            pct(fast.error),
            fast.wall_s,
            best.label,
            pct(best.error),
            best.wall_s,
            best.wall_s / fast.wall_s.max(1e-9),
            names.join("; ")
        );
        if let (Some(a), Some(b)) = (
            find(outcomes, &scene, "rayon f64"),
            find(outcomes, &scene, "rayon f32"),
        ) {
            let _ = write!(
                md,
                " f32 against f64 (rayon): error {} against {}, {:.2}x the speed.",
                pct(b.error),
                pct(a.error),
                a.wall_s / b.wall_s.max(1e-9)
            );
        }
        if let Some(p) = order(outcomes, &scene) {
            let _ = write!(md, " Error against spacing: order {p:.2}.");
        }
        md.push('\n');
    }
    md
}

/// The whole report.
pub fn report(outcomes: &[Outcome], ctx: &Context) -> String {
    let mut md = String::from("# sph report: speed against error\n\n## Conclusions\n\n");
    md.push_str(&conclusions(outcomes));
    let _ = write!(
        md,
        "\n## Where\n\n- machine: {}\n- GPU: {}\n- commit: {}\n- mode: {} ({:.0} s in all)\n- errors: dam-break-2d, the mean relative error of the surge front against Martin & Moyce (1952) over 0.8 <= T <= 3, averaged over their two series; hydrostatic-2d, the relative L2 error of the time-averaged pressure over the whole column against the exact pressure of the weakly compressible column (`sph::validation::hydrostatic_pressure`); taylor-green-2d, the L1 error of the speed at the scene's end (`sph::validation::taylor_green_error`); poiseuille-2d, the largest L-infinity error of the velocity over the steady peak at a tenth of the duration and at its end (`sph::validation::channel`); dam-break-lobovsky, the share of the four wall sensors' experimental samples at which the simulated pressure (2 ms moving average) lies outside the experiments' 2.5-97.5 % band (`sph::validation::lobovsky`). Wall times include building the solver and measuring.\n\n",
        ctx.machine,
        ctx.gpu.as_deref().unwrap_or("none (gpu runs left out)"),
        ctx.commit,
        if ctx.quick { "--quick" } else { "full" },
        ctx.total_s
    );
    md.push_str("Plots: `error_vs_wall.svg` (Pareto front marked), `error_vs_resolution.svg` (fitted order; the Taylor-Green vortex's convergence is its line), `throughput_vs_particles.svg`");
    let cases: Vec<&str> = outcomes
        .iter()
        .flat_map(|o| o.plots.iter().map(|(name, _)| name.as_str()))
        .collect();
    if !cases.is_empty() {
        let _ = write!(md, ", and the cases' own: `{}`", cases.join("`, `"));
    }
    md.push_str(". Every figure: `results.csv`.\n\n## Runs\n\n");
    md.push_str("| scene | factor | setting | backend | precision | kernel | time step | particles | steps | wall (s) | particle-steps/s | sim s / wall s | error | detail |\n|---|---|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---|\n");
    for o in outcomes {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2} | {:.3e} | {:.3} | {} | {} |",
            o.scene,
            o.factor,
            o.label,
            o.backend,
            o.precision,
            o.kernel,
            o.time_step,
            o.particles,
            o.steps,
            o.wall_s,
            o.throughput(),
            o.speed(),
            pct(o.error),
            o.detail
        );
    }
    md
}
