//! Contract: `sph report --quick` runs the dam break over resolutions,
//! backends, precisions, time steps, kernels, density models, wall layers,
//! wall friction, DFSPH and the smoothing length, and writes report.md
//! (conclusions first, machine, commit, a row per run), results.csv and
//! the three SVG plots; bad arguments, a scene it cannot measure among
//! them, are input errors. (This is the one CI run of the command, on the
//! dam break alone, `--scene dam-break-2d`: its tank half took 120 of the
//! whole quick report's 170 s here, the GPU's run on lavapipe 52 s of it;
//! the tank's plans are checked in `report::matrix`'s unit tests.)

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use std::process::Command;

#[test]
fn quick_report_writes_every_output() {
    // The dam break's half of `sph report --quick` (its tank half takes
    // twice as long; the matrix of both is checked in the crate's unit
    // tests, report::matrix::tests).
    let out = std::env::temp_dir().join(format!("sph-report-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "report",
            "--quick",
            "--scene",
            "dam-break-2d",
            "--quiet",
            "--out",
        ])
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
        "Pareto front",
        "- machine: ",
        "- commit: ",
        "cubic-spline",
        "rayon f32",
        "serial f64",
        "CFL factors x0.5",
        "fixed dt",
        "continuity density (delta 0.1)",
        "layered walls",
        "wall friction (Spalding, water)",
        "DFSPH (jacobi)",
        "h = 4 dx",
    ] {
        assert!(md.contains(needle), "report.md lacks {needle}:\n{md}");
    }
    assert!(!md.contains("**hydrostatic-2d**"), "{md}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    // 14 runs of the dam break without a GPU, one more with one; 3
    // resolutions.
    let rows = csv.lines().count() - 1;
    assert!((14..=15).contains(&rows), "{rows} rows:\n{csv}");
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
fn quick_report_draws_the_poiseuille_profiles() {
    // One of the exact-flow cases end to end: its error, its rows and its
    // own plot, the profiles against the series.
    let out = std::env::temp_dir().join(format!("sph-report-pois-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "report",
            "--quick",
            "--scene",
            "poiseuille-2d",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in [
        "**poiseuille-2d**",
        "L-inf of the velocity over U",
        "poiseuille_profiles.svg",
        "CFL factors x0.5",
    ] {
        assert!(md.contains(needle), "report.md lacks {needle}:\n{md}");
    }
    let svg = std::fs::read_to_string(out.join("poiseuille_profiles.svg")).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("series at t"),
        "{svg}"
    );
    // The baseline (360 particles) within the 1 % the channel test holds.
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let baseline = csv.lines().find(|l| l.contains(",baseline,")).unwrap();
    let error: f64 = baseline.split(',').nth(14).unwrap().parse().unwrap();
    assert!(error <= 0.01, "{baseline}");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_scene_the_report_cannot_measure_is_an_input_error() {
    let out = std::env::temp_dir().join(format!("sph-report-bad-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["report", "--scene", "seed-1", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("--scene") && e.contains("seed-1") && e.contains("hydrostatic-2d"),
        "{e}"
    );
    assert!(
        !out.exists(),
        "the refused report created {}",
        out.display()
    );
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
