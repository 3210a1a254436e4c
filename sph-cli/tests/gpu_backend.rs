//! Contract: `sph run --backend gpu` runs end to end (f32 by default) and
//! writes the same run directory as the CPU backends; with no Vulkan driver
//! it fails with a message that says so and how to get one, naming the
//! non-Vulkan adapters it did find (a GL-only machine), instead of falling
//! back to another backend; asking the GPU for f64 is an input error.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::common::gpu_here;
use std::process::Command;

#[test]
fn gpu_backend_runs_end_to_end() {
    if !gpu_here() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("sph-cli-gpu-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            "seed-1",
            "--backend",
            "gpu",
            "--steps",
            "20",
            "--format",
            "vtk,csv",
            "--quiet",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["backend"], "gpu");
    assert_eq!(s["precision"], "f32");
    assert_eq!(s["steps"], 20);
    let csv = std::fs::read_to_string(dir.join("frames/frame_000020.csv")).unwrap();
    assert_eq!(csv.lines().count(), 101);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn no_vulkan_driver_is_a_clear_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            "seed-1",
            "--backend",
            "gpu",
            "--steps",
            "1",
            "--quiet",
            "--out",
        ])
        .arg(std::env::temp_dir().join(format!("sph-cli-novk-{}", std::process::id())))
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("no Vulkan adapter") && e.contains("mesa-vulkan-drivers"),
        "{e}"
    );
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn gpu_f64_is_an_input_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", "seed-1", "--backend", "gpu", "--precision", "f64"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("f32"));
}
