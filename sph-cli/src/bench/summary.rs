//! The bench's Markdown summary: throughput table, log-log slopes, rayon
//! efficiency, and the step sweep's fitted setup and per-step times.

use super::{Setup, SizePoint, StepPoint, precision_of};
use sph::Precision;
use std::fmt::Write as _;

/// Least-squares slope and intercept of `y` against `x`.
pub fn fit(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let slope = sxy / sxx;
    Some((slope, my - slope * mx))
}

/// Distinct (scene, backend) pairs in first-seen order.
fn series<'a>(keys: impl Iterator<Item = (&'a str, &'static str)>) -> Vec<(String, &'static str)> {
    let mut out: Vec<(String, &'static str)> = Vec::new();
    for (s, b) in keys {
        if !out.iter().any(|(x, y)| x == s && *y == b) {
            out.push((s.to_owned(), b));
        }
    }
    out
}

/// The summary as Markdown.
pub fn markdown(sizes: &[SizePoint], steps: &[StepPoint], setup: &Setup) -> String {
    let mut md = String::from("# sph bench\n\n");
    let _ = writeln!(
        md,
        "CPU precision {:?}, rayon threads {}, {} timed steps per size after 2 warm-up steps. Plots: particles.svg (time per step against particles, log-log), steps.svg (wall time against steps, building included).\n",
        setup.precision, setup.threads, setup.measure_steps
    );
    md.push_str("| scene | backend | precision | particles | ms / step | particle-steps/s |\n|---|---|---|---:|---:|---:|\n");
    for p in sizes {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.3} | {:.3e} |",
            p.scene,
            p.backend,
            precision_of(p.backend, setup.precision),
            p.particles,
            p.ms_per_step(),
            p.throughput()
        );
    }
    md.push_str(
        "\n| scene | backend | slope of log(time/step) on log(particles) |\n|---|---|---:|\n",
    );
    for (scene, backend) in series(sizes.iter().map(|p| (p.scene.as_str(), p.backend))) {
        let pts: Vec<(f64, f64)> = sizes
            .iter()
            .filter(|p| p.scene == scene && p.backend == backend)
            .map(|p| ((p.particles as f64).ln(), p.ms_per_step().ln()))
            .collect();
        let slope = fit(&pts).map_or("-".to_owned(), |(s, _)| format!("{s:.3}"));
        let _ = writeln!(md, "| {scene} | {backend} | {slope} |");
    }
    let pairs: Vec<(&SizePoint, &SizePoint)> = sizes
        .iter()
        .filter(|p| p.backend == "serial")
        .filter_map(|s| {
            sizes
                .iter()
                .find(|r| r.backend == "rayon" && r.scene == s.scene && r.particles == s.particles)
                .map(|r| (s, r))
        })
        .collect();
    if !pairs.is_empty() {
        let _ = writeln!(
            md,
            "\n| scene | particles | rayon speed-up | efficiency ({} threads) |\n|---|---:|---:|---:|",
            setup.threads
        );
        for (s, r) in pairs {
            let speedup = s.ms_per_step() / r.ms_per_step();
            let _ = writeln!(
                md,
                "| {} | {} | {:.2} | {:.0} % |",
                s.scene,
                s.particles,
                speedup,
                100.0 * speedup / setup.threads as f64
            );
        }
    }
    md.push_str("\n| scene | backend | particles | fitted setup (s) | fitted time per step (ms) |\n|---|---|---:|---:|---:|\n");
    for (scene, backend) in series(steps.iter().map(|p| (p.scene.as_str(), p.backend))) {
        let of: Vec<&StepPoint> = steps
            .iter()
            .filter(|p| p.scene == scene && p.backend == backend)
            .collect();
        let pts: Vec<(f64, f64)> = of.iter().map(|p| (p.steps as f64, p.wall_s)).collect();
        let (per, setup_s) = fit(&pts).unwrap_or((f64::NAN, f64::NAN));
        let _ = writeln!(
            md,
            "| {scene} | {backend} | {} | {setup_s:.4} | {:.3} |",
            of.first().map_or(0, |p| p.particles),
            1e3 * per
        );
    }
    machine_and_stages(&mut md, sizes, setup);
    md
}

/// The machine's measured bandwidth and arithmetic peak, and where each
/// series' time goes at its largest size: each stage's time per step,
/// share, time per particle-step, its work model's bytes and flops per
/// particle-step, the rates they were achieved at against the measured
/// limits, and the time the nearer limit allows as a share of the time
/// taken (100 % is at the limit).
fn machine_and_stages(md: &mut String, sizes: &[SizePoint], setup: &Setup) {
    if !setup.bandwidth.is_empty() {
        md.push_str("\n| memory bandwidth (STREAM, best of 5) | threads | array MiB | copy GB/s | triad GB/s |\n|---|---:|---:|---:|---:|\n");
        for b in &setup.bandwidth {
            let _ = writeln!(
                md,
                "| measured | {} | {} | {:.2} | {:.2} |",
                b.threads, b.mib, b.copy_gbs, b.triad_gbs
            );
        }
    }
    if !setup.flops.is_empty() {
        md.push_str("\n| arithmetic peak (multiply-add chains, this build's instructions, best of 5) | threads | f32 GFLOP/s | f64 GFLOP/s |\n|---|---:|---:|---:|\n");
        for f in &setup.flops {
            let _ = writeln!(
                md,
                "| measured | {} | {:.2} | {:.2} |",
                f.threads, f.f32_gflops, f.f64_gflops
            );
        }
    }
    for (scene, backend) in series(sizes.iter().map(|p| (p.scene.as_str(), p.backend))) {
        let Some(p) = sizes
            .iter()
            .filter(|p| p.scene == scene && p.backend == backend && !p.stages.is_empty())
            .max_by_key(|p| p.particles)
        else {
            continue;
        };
        let threads = super::threads_of(backend, setup.threads);
        let triad = setup
            .bandwidth
            .iter()
            .find(|b| b.threads == threads)
            .map(|b| b.triad_gbs);
        // The GPU computes in f32; the CPU in the bench's precision.
        let f64_arith = backend != "gpu" && setup.precision == Precision::F64;
        let peak = setup.flops.iter().find(|f| f.threads == threads).map(|f| {
            if f64_arith {
                f.f64_gflops
            } else {
                f.f32_gflops
            }
        });
        let total: f64 = p.stages.iter().map(|s| s.seconds).sum();
        let _ = writeln!(
            md,
            "\nWhere the time goes: {scene}, {backend}, {} particles, {} steps (stages {:.1} % of the wall time). \
             Bytes and flops are each stage's work model (sph-cpu/src/scheme/work.rs: compulsory traffic, \
             operations as written); each rate is given with its share of the measured triad bandwidth or \
             arithmetic peak, and the last column is the time the nearer of the two limits allows over the \
             time taken.\n\n| stage | runs / step | ms / step | share | ns / particle-step | bytes / particle-step | \
             flops / particle-step | GB/s (of triad) | GFLOP/s (of peak) | of the nearer limit |\n\
             |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
            p.particles,
            p.steps,
            100.0 * total / p.wall_s
        );
        let mut stages: Vec<_> = p.stages.iter().filter(|s| s.runs > 0).collect();
        stages.sort_by(|a, b| b.seconds.total_cmp(&a.seconds));
        let particle_steps = p.particles as f64 * p.steps as f64;
        for s in stages {
            let modelled = s.bytes > 0.0 || s.flops > 0.0;
            let per = |x: f64| {
                if modelled {
                    format!("{:.0}", x / particle_steps)
                } else {
                    "-".to_owned()
                }
            };
            let rate = |x: f64, limit: Option<f64>| {
                if !modelled || s.seconds <= 0.0 {
                    return "-".to_owned();
                }
                let g = x / s.seconds / 1e9;
                match limit {
                    Some(l) if l > 0.0 => format!("{g:.2} ({:.0} %)", 100.0 * g / l),
                    _ => format!("{g:.2}"),
                }
            };
            let nearer = match (modelled, triad, peak) {
                (true, Some(bw), Some(pk)) if s.seconds > 0.0 => {
                    let bound = (s.bytes / (bw * 1e9)).max(s.flops / (pk * 1e9));
                    format!("{:.1} %", 100.0 * bound / s.seconds)
                }
                _ => "-".to_owned(),
            };
            let _ = writeln!(
                md,
                "| {} | {:.1} | {:.3} | {:.1} % | {:.1} | {} | {} | {} | {} | {nearer} |",
                s.name,
                s.runs as f64 / p.steps as f64,
                1e3 * s.seconds / p.steps as f64,
                100.0 * s.seconds / total.max(f64::MIN_POSITIVE),
                1e9 * s.seconds / particle_steps,
                per(s.bytes),
                per(s.flops),
                rate(s.bytes, triad),
                rate(s.flops, peak),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fit;

    #[test]
    fn fit_recovers_a_line() {
        let pts: Vec<(f64, f64)> = (0..5)
            .map(|i| (f64::from(i), 2.0 * f64::from(i) + 1.0))
            .collect();
        let (s, c) = fit(&pts).unwrap();
        assert!((s - 2.0).abs() < 1e-12 && (c - 1.0).abs() < 1e-12);
        assert!(fit(&pts[..1]).is_none());
    }
}
