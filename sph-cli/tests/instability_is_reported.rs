//! Contract (issue 15, point 5): a run whose non-penetration guard acts on
//! more than 10 % of particle-steps over a frame interval says so, on
//! stderr while it runs and in summary.json's `warnings`, with advice that
//! fits the cause; a sound run has no warning.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use std::path::PathBuf;
use std::process::Command;

fn run(name: &str, sets: &[&str]) -> (serde_json::Value, String) {
    let out: PathBuf =
        std::env::temp_dir().join(format!("sph-cli-guard-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sph"));
    cmd.args(["run", "seed-1", "--quiet", "--until", "4"]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let o = cmd.arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    let summary =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    (summary, err)
}

#[test]
fn a_run_held_in_by_the_guard_is_reported_with_advice() {
    // Stiffness 1e7 with the write-up's fixed dt = 0.02 s: c = 3.2e3 m/s,
    // two hundred times the acoustic limit; the run "completes" with the
    // guard acting on nearly every particle-step.
    let (s, err) = run("stiff", &["physics.eos.stiffness=1e7"]);
    assert_eq!(s["status"], "completed");
    let warnings = s["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = warnings[0].as_str().unwrap();
    assert!(w.contains("non-penetration guard acted on"), "{w}");
    assert!(
        w.contains("acoustic limit") && w.contains("type = \"cfl\""),
        "{w}"
    );
    assert!(err.contains("warning: the non-penetration guard"), "{err}");
}

#[test]
fn the_write_ups_own_run_has_no_warning() {
    let (s, err) = run("plain", &[]);
    assert_eq!(s["warnings"].as_array().unwrap().len(), 0, "{s}");
    assert!(!err.contains("warning"), "{err}");
}
