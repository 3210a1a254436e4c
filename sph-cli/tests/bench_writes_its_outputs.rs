//! Contract: `sph bench` writes particles.csv, steps.csv, stages.csv,
//! particles.svg, steps.svg and bench.md with one row per timing, the
//! log-log slope, the rayon efficiency, the measured memory bandwidth and
//! arithmetic peak, and where each CPU series' time goes, stage by stage,
//! with each stage's counted bytes and flops against those limits;
//! bad arguments are input errors (exit 2) naming the argument.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::common::gpu_here;
use std::process::Command;

fn sph() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sph"))
}

/// Runs a small bench (100 and 400 particles, 2 and 4 steps) of `scenes`
/// on `backends` into a fresh directory, which it returns.
fn small_bench(tag: &str, scenes: &str, backends: &str) -> std::path::PathBuf {
    let out = std::env::temp_dir().join(format!("sph-bench-{tag}-{}", std::process::id()));
    let o = sph()
        .args(["bench", "--scene", scenes, "--backend", backends])
        .args([
            "--particles",
            "100,400",
            "--steps",
            "2,4",
            "--measure-steps",
            "2",
            "--bandwidth-mib",
            "8",
        ])
        .args(["--threads", "2", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn bench_writes_csv_plots_and_summary() {
    let out = small_bench("cpu", "seed-1,bowl-3d", "serial,rayon");
    let sizes = std::fs::read_to_string(out.join("particles.csv")).unwrap();
    let mut lines = sizes.lines();
    assert_eq!(
        lines.next().unwrap(),
        "scene,backend,precision,threads,particles,steps,wall_s,ms_per_step,particle_steps_per_s"
    );
    // 2 scenes x 2 backends x 2 sizes.
    assert_eq!(lines.count(), 8, "{sizes}");
    let steps = std::fs::read_to_string(out.join("steps.csv")).unwrap();
    assert_eq!(steps.lines().count(), 1 + 2 * 2 * 2, "{steps}");
    for svg in ["particles.svg", "steps.svg"] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg") && text.contains("seed-1 serial"),
            "{svg}"
        );
    }
    let md = std::fs::read_to_string(out.join("bench.md")).unwrap();
    assert!(
        md.contains("slope of log(time/step)") && md.contains("efficiency (2 threads)"),
        "{md}"
    );
    // The bandwidth and the arithmetic peak on one thread and on the
    // bench's two, and a stage table per series.
    assert_eq!(md.matches("| measured | ").count(), 4, "{md}");
    assert!(
        md.contains("memory bandwidth") && md.contains("arithmetic peak"),
        "{md}"
    );
    assert_eq!(md.matches("Where the time goes:").count(), 4, "{md}");
    // Every stage of every timed size, with its share of the stages'
    // time: the shares of one size sum to 1.
    let stages = std::fs::read_to_string(out.join("stages.csv")).unwrap();
    let rows: Vec<Vec<&str>> = stages
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert!(rows.iter().any(|r| r[6] == "\"neighbours\""), "{stages}");
    let share: f64 = rows
        .iter()
        .filter(|r| r[0] == "seed-1" && r[1] == "serial" && r[4] == "100")
        .map(|r| r[10].parse::<f64>().unwrap())
        .sum();
    assert!((share - 1.0).abs() < 1e-6, "{share}: {stages}");
    // The CPU stages' work models: bytes and flops per particle-step, and
    // in the summary each stage's rates against the measured limits.
    let header = stages.lines().next().unwrap();
    assert!(
        header.ends_with(",bytes_per_particle_step,flops_per_particle_step"),
        "{header}"
    );
    for stage in ["\"neighbours\"", "\"forces\""] {
        assert!(
            rows.iter()
                .filter(|r| r[6] == stage && r[1] != "gpu")
                .all(|r| r[11].parse::<f64>().unwrap() > 0.0
                    && r[12].parse::<f64>().unwrap() > 0.0),
            "{stage}: {stages}"
        );
    }
    assert_eq!(md.matches("| of the nearer limit |").count(), 4, "{md}");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn bench_times_the_gpu_backend() {
    if !gpu_here() {
        return;
    }
    // lavapipe in CI: the figures say nothing about GPU speed, only that
    // the backend is timed like the others.
    let out = small_bench("gpu", "seed-1", "gpu");
    let sizes = std::fs::read_to_string(out.join("particles.csv")).unwrap();
    assert_eq!(
        sizes.lines().filter(|l| l.contains(",gpu,f32,0,")).count(),
        2,
        "{sizes}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn bad_bench_arguments_are_input_errors() {
    for (args, word) in [
        (vec!["--particles", "0"], "--particles"),
        (vec!["--steps", "0"], "--steps"),
        (vec!["--measure-steps", "0"], "--measure-steps"),
        (vec!["--scene", "no-such-scene"], "unknown scene"),
        (vec!["--threads", "0"], "--threads"),
    ] {
        let o = sph()
            .arg("bench")
            .args(&args)
            .arg("--quiet")
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(word), "{args:?}: {e}");
    }
}
