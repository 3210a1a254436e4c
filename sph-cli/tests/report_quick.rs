//! Contract: `sph report --quick` runs the dam break and the hydrostatic
//! tank over resolutions, backends, precisions, time steps, kernels, density
//! models, wall layers, diffusion limiters and wall friction, and
//! writes report.md (conclusions first, machine, commit, a row per run),
//! results.csv and the three SVG plots; bad arguments are input errors.
//! (This is the one CI run of the command; about a minute here.)

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use std::process::Command;

#[test]
fn quick_report_writes_every_output() {
    let out = std::env::temp_dir().join(format!("sph-report-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["report", "--quick", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let conclusions = md.find("## Conclusions").unwrap();
    let runs = md.find("## Runs").unwrap();
    assert!(conclusions < runs);
    for needle in [
        "**dam-break-2d**",
        "**hydrostatic-2d**",
        "Pareto front",
        "- machine: ",
        "- commit: ",
        "cubic-spline",
        "rayon f32",
        "serial f64",
        "CFL factors x0.5",
        "fixed dt",
        "continuity density (delta 0.1)",
        "summed density",
        "layered walls",
        "continuum walls",
        "diffusion not dissipative",
        "wall friction (Spalding, water)",
    ] {
        assert!(md.contains(needle), "report.md lacks {needle}:\n{md}");
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    // 14 runs of the dam break and 13 of the tank without a GPU, one more
    // each with one; 3 resolutions each.
    let rows = csv.lines().count() - 1;
    assert!((27..=29).contains(&rows), "{rows} rows:\n{csv}");
    for svg in [
        "error_vs_wall.svg",
        "error_vs_resolution.svg",
        "throughput_vs_particles.svg",
    ] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        assert!(
            text.starts_with("<svg")
                && text.contains("Pareto") | text.contains("order") | text.contains("rayon"),
            "{svg}"
        );
    }
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn bad_report_arguments_are_input_errors() {
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["report", "--threads", "0", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--threads"));
}
