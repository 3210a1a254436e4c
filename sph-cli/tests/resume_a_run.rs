//! Contract (issue 15, point 7): `sph run` leaves a checkpoint at every
//! ending, and `sph run --resume RUN_DIR` goes on from it.
//! - A run stopped early (`--steps`) or by SIGTERM, resumed to the end,
//!   writes the same frames, byte for byte, as the run that was never
//!   stopped (serial f64 and rayon f32), and its summary counts every step
//!   and names the step it resumed at.
//! - A finished run resumes only to a later `--until`.
//! - A corrupted, truncated, foreign or missing checkpoint, one from
//!   another run, or a backend or precision it was not written by, is exit
//!   2 with a message naming the problem, and the run directory is left as
//!   it was.
//! - On the GPU a run resumes and completes.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::common;

use common::{contents, gpu_here, sph, stderr, summary, temp_dir};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// `dam-break-2d` to `until` (or `--steps N` where `until` is `steps=N`)
/// with `extra` arguments into `out`, CSV and VTK frames every 10 steps.
fn run(out: &Path, until: &str, extra: &[&str]) -> std::process::Output {
    let stop = match until.strip_prefix("steps=") {
        Some(n) => ["--steps", n],
        None => ["--until", until],
    };
    let mut args = vec![
        "run",
        "dam-break-2d",
        stop[0],
        stop[1],
        "--every",
        "10",
        "--format",
        "csv,vtk",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    sph(&args)
}

fn resume(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", "--resume", dir.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    sph(&args)
}

/// The frames of `dir` by name.
fn frames(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut all: Vec<_> = std::fs::read_dir(dir.join("frames"))
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    all.sort();
    all
}

/// Every frame of `whole` is in `resumed`, byte for byte; `resumed` may
/// hold one more, where the stopped run ended.
fn same_frames(whole: &Path, resumed: &Path, what: &str) {
    let (a, b) = (frames(whole), frames(resumed));
    for (name, bytes) in &a {
        let other = b.iter().find(|(n, _)| n == name);
        assert!(other.is_some(), "{what}: {name} missing after resume");
        assert!(
            other.unwrap().1 == *bytes,
            "{what}: {name} differs after resume"
        );
    }
    assert!(
        b.len() <= a.len() + 2,
        "{what}: {} frames against {}",
        b.len(),
        a.len()
    );
}

#[test]
fn a_run_stopped_early_and_resumed_writes_the_same_frames() {
    for (label, extra) in [
        ("serial f64", ["--backend", "serial", "--precision", "f64"]),
        ("rayon f32", ["--backend", "rayon", "--precision", "f32"]),
    ] {
        let whole = temp_dir(&format!("whole-{}", &label[..5]));
        let parted = temp_dir(&format!("parted-{}", &label[..5]));
        assert!(run(&whole, "0.01", &extra).status.success(), "{label}");
        let total = summary(&whole)["steps"].as_u64().unwrap();
        // Stop after 37 steps (not a frame step), with checkpoints after
        // every second frame.
        let mut first: Vec<&str> = extra.to_vec();
        first.extend(["--checkpoint-every", "2"]);
        let o = run(&parted, "steps=37", &first);
        assert!(o.status.success(), "{label}: {}", stderr(&o));
        assert_eq!(summary(&parted)["checkpoint_step"], 37);
        let o = resume(&parted, &["--until", "0.01"]);
        assert!(o.status.success(), "{label}: {}", stderr(&o));
        let s = summary(&parted);
        assert_eq!(s["status"], "completed");
        assert_eq!(s["steps"].as_u64().unwrap(), total, "{label}");
        assert_eq!(s["resumed_at"], serde_json::json!([37]));
        assert_eq!(s["sim_time"], summary(&whole)["sim_time"]);
        same_frames(&whole, &parted, label);
        // The series lists every frame file there is.
        let pvd = std::fs::read_to_string(parted.join("frames.pvd")).unwrap();
        for (name, _) in frames(&parted).iter().filter(|(n, _)| n.ends_with(".vtp")) {
            assert!(
                pvd.contains(name.as_str()),
                "{label}: {name} not in the series"
            );
        }
    }
}

#[test]
fn a_run_ended_by_sigterm_resumes_to_its_end() {
    let whole = temp_dir("sig-whole");
    let parted = temp_dir("sig-parted");
    let extra = ["--backend", "serial", "--precision", "f32"];
    assert!(run(&whole, "0.03", &extra).status.success());
    let mut child = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            "dam-break-2d",
            "--until",
            "0.03",
            "--every",
            "10",
            "--format",
            "csv,vtk",
            "--quiet",
            "--backend",
            "serial",
            "--precision",
            "f32",
            "--out",
        ])
        .arg(&parted)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let first = parted.join("frames/frame_000010.csv");
    let start = Instant::now();
    while !first.exists() && start.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(143));
    let s = summary(&parted);
    assert_eq!(s["status"], "interrupted");
    let at = s["steps"].as_u64().unwrap();
    assert_eq!(s["checkpoint_step"].as_u64(), Some(at));
    assert!(
        at < summary(&whole)["steps"].as_u64().unwrap(),
        "the run ended before the signal"
    );
    // No --until: the run goes on to the end it had.
    let o = resume(&parted, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&parted);
    assert_eq!(s["status"], "completed");
    assert_eq!(s["steps"], summary(&whole)["steps"]);
    assert_eq!(s["resumed_at"], serde_json::json!([at]));
    same_frames(&whole, &parted, "after SIGTERM");
}

#[test]
fn a_finished_run_resumes_only_further() {
    let dir = temp_dir("finished");
    assert!(
        run(&dir, "0.005", &["--backend", "serial"])
            .status
            .success()
    );
    let before = contents(&dir);
    let o = resume(&dir, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("already at step"), "{}", stderr(&o));
    assert!(stderr(&o).contains("--until"), "{}", stderr(&o));
    assert!(
        contents(&dir) == before,
        "a refused resume changed the directory"
    );
    let o = resume(&dir, &["--until", "0.008"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&dir);
    assert!((s["sim_time"].as_f64().unwrap() - 0.008).abs() < 1e-12);
}

/// Copies `from`'s files into a fresh `to`.
fn copy_run(from: &Path, to: &Path) {
    for (path, bytes) in contents(from) {
        let rel = path.strip_prefix(from).unwrap();
        let dest = to.join(rel);
        std::fs::create_dir_all(dest.parent().unwrap()).unwrap();
        std::fs::write(dest, bytes).unwrap();
    }
}

/// What spoils a copy of a good run directory.
type Spoil = Box<dyn Fn(&Path)>;

#[test]
fn bad_checkpoints_are_refused_with_the_directory_untouched() {
    let good = temp_dir("bad-source");
    assert!(
        run(&good, "0.003", &["--backend", "serial"])
            .status
            .success()
    );
    let other = temp_dir("bad-other");
    let o = sph(&[
        "run",
        "seed-2",
        "--steps",
        "5",
        "--quiet",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let ck = std::fs::read(good.join("checkpoint.sph")).unwrap();
    let mut flipped = ck.clone();
    let k = flipped.len() / 2;
    flipped[k] ^= 0x01;
    let cases: Vec<(&str, Spoil, &str)> = vec![
        (
            "flipped",
            Box::new(move |d: &Path| std::fs::write(d.join("checkpoint.sph"), &flipped).unwrap()),
            "corrupted: checksum",
        ),
        (
            "truncated",
            Box::new({
                let ck = ck.clone();
                move |d: &Path| {
                    std::fs::write(d.join("checkpoint.sph"), &ck[..ck.len() / 3]).unwrap()
                }
            }),
            "truncated",
        ),
        (
            "foreign",
            Box::new(|d: &Path| {
                std::fs::copy(d.join("scene.toml"), d.join("checkpoint.sph"))
                    .map(|_| ())
                    .unwrap()
            }),
            "not an sph checkpoint",
        ),
        (
            "another run's",
            Box::new({
                let other: PathBuf = other.clone();
                move |d: &Path| {
                    std::fs::copy(other.join("checkpoint.sph"), d.join("checkpoint.sph")).unwrap();
                }
            }),
            "belongs to another run",
        ),
        (
            "missing",
            Box::new(|d: &Path| std::fs::remove_file(d.join("checkpoint.sph")).unwrap()),
            "no checkpoint.sph",
        ),
        (
            "gpu for a cpu run",
            Box::new(|_: &Path| {}),
            "resumes on serial",
        ),
        (
            "f32 for an f64 run",
            Box::new(|_: &Path| {}),
            "computed in f64",
        ),
    ];
    for (what, spoil, expected) in cases {
        let dir = temp_dir(&format!("bad-{}", what.replace(' ', "-").replace('\'', "")));
        copy_run(&good, &dir);
        spoil(&dir);
        let before = contents(&dir);
        let extra: &[&str] = match what {
            "gpu for a cpu run" => &["--backend", "gpu"],
            "f32 for an f64 run" => &["--precision", "f32"],
            _ => &[],
        };
        let o = resume(&dir, extra);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains(expected), "{what}: {err}");
        assert!(!err.contains("panicked"), "{what}: {err}");
        assert!(
            contents(&dir) == before,
            "{what}: the refused resume changed the directory"
        );
    }
}

#[test]
fn a_gpu_run_resumes_and_completes() {
    if !gpu_here() {
        return;
    }
    let dir = temp_dir("gpu");
    let o = run(&dir, "steps=15", &["--backend", "gpu"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = resume(&dir, &["--until", "0.004"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&dir);
    assert_eq!(s["status"], "completed");
    assert_eq!(s["backend"], "gpu");
    assert_eq!(s["resumed_at"], serde_json::json!([15]));
    assert!((s["sim_time"].as_f64().unwrap() - 0.004).abs() < 1e-9);
}
