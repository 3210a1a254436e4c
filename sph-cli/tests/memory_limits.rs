//! Contract (issue 15, point 3): limits are named before they bite.
//! - A run that cannot fit (a billion particles here, or a scene over a
//!   `ulimit -v`) exits 2 within seconds, before validation walks its
//!   particles, with the memory it needs and the memory there is.
//! - The estimate (`sph::memory::estimate`) holds the measured peak memory
//!   of real runs, within twice it: it refuses what cannot fit and not what
//!   can.
//! - `--threads` beyond the bound is exit 2, at once.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::common::{stderr, temp_dir};
use sph::core::scene::Scene;
use sph::{Backend, Precision};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn builtin(name: &str) -> Scene {
    Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap()
}

#[test]
fn a_billion_particles_are_refused_at_once_with_both_figures() {
    let start = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            "dam-break-2d",
            "--set",
            "fluid[0].counts=[31623,31623]",
            "--out",
        ])
        .arg(temp_dir("mem-billion"))
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("1000014129 particles")
            && e.contains("GiB of memory")
            && e.contains("is available"),
        "{e}"
    );
    // Validation alone walks the billion particles for about 20 s.
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "{:?}",
        start.elapsed()
    );
    assert!(
        !temp_dir("mem-billion").exists(),
        "the run directory was created"
    );
}

#[test]
fn an_address_space_limit_is_named() {
    // 4e6 particles of dam-break-2d need about 2.6 GB; `ulimit -v` leaves
    // 1.5 GB.
    let dir = temp_dir("mem-ulimit");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = sph::scenes::resized(&builtin("dam-break-2d"), 4_000_000);
    let file = dir.join("big.toml");
    std::fs::write(&file, scene.to_toml_string().unwrap()).unwrap();
    let o = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "ulimit -v 1500000 && exec {} run {} --backend serial --steps 1 --out {}",
            env!("CARGO_BIN_EXE_sph"),
            file.display(),
            dir.join("out").display()
        ))
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("ulimit -v"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Peak resident memory of a `sph run`, read from /proc while it runs
/// (VmHWM only grows, so the last reading is the peak up to then).
fn peak_kb(args: &[&str], out: &Path) -> f64 {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let status = format!("/proc/{}/status", child.id());
    let mut peak = 0.0f64;
    loop {
        if let Ok(text) = std::fs::read_to_string(&status)
            && let Some(kb) = text
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.split_whitespace().next())
                .and_then(|v| v.parse::<f64>().ok())
        {
            peak = peak.max(kb);
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(child.wait().unwrap().success());
    peak
}

#[test]
fn the_estimate_holds_measured_runs_within_twice() {
    if !Path::new("/proc/self/status").exists() {
        return; // the measurement reads Linux's /proc
    }
    let dir = temp_dir("mem-calibrate");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, n, backend, precision) in [
        ("dam-break-2d", 300_000, "serial", "f64"),
        ("dam-break-2d", 300_000, "rayon", "f32"),
        ("bowl-3d", 100_000, "serial", "f64"),
        ("dam-break-2d-dfsph", 100_000, "rayon", "f64"),
    ] {
        let small = sph::scenes::resized(&builtin(name), 1000);
        let big = sph::scenes::resized(&builtin(name), n);
        let mut measured = Vec::new();
        for (k, scene) in [&small, &big].into_iter().enumerate() {
            let file = dir.join(format!("{name}-{k}.toml"));
            std::fs::write(&file, scene.to_toml_string().unwrap()).unwrap();
            let out = dir.join(format!("{name}-{backend}-{k}"));
            let args = [
                "run",
                file.to_str().unwrap(),
                "--backend",
                backend,
                "--precision",
                precision,
                "--steps",
                "3",
                "--every",
                "1",
                "--format",
                "vtk,csv",
                "--quiet",
            ];
            measured.push(peak_kb(&args, &out) * 1024.0);
        }
        let grown = measured[1] - measured[0];
        let p = if precision == "f32" {
            Precision::F32
        } else {
            Precision::F64
        };
        let b = if backend == "serial" {
            Backend::Serial
        } else {
            Backend::Rayon
        };
        let est =
            sph::memory::estimate(&big, b, p).host() - sph::memory::estimate(&small, b, p).host();
        let ratio = est / grown;
        eprintln!(
            "{name} {backend} {precision}: measured {grown:.3e} B, estimated {est:.3e} B, ratio {ratio:.2}"
        );
        assert!(
            (1.0..=2.0).contains(&ratio),
            "{name} {backend} {precision}: ratio {ratio:.2}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn threads_beyond_the_bound_are_refused_at_once() {
    let start = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            "seed-1",
            "--threads",
            "18446744073709551615",
            "--out",
        ])
        .arg(temp_dir("mem-threads"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--threads: at most"), "{}", stderr(&o));
    assert!(start.elapsed() < Duration::from_secs(10));
}
