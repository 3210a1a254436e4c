//! Contract: interrupting `sph run` with SIGINT stops it at a step boundary
//! and leaves a readable run directory: complete frames only (each parses),
//! a series listing them, and a `summary.json` that says it was interrupted.
//! Exit code 130.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn sigint_leaves_complete_frames_and_an_interrupted_summary() {
    let dir = std::env::temp_dir().join(format!("sph-cli-sigint-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let child = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run", "seed-40k", "--steps", "1000000", "--every", "2", "--quiet", "--out",
        ])
        .arg(&dir)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until a few frames exist, then interrupt.
    let start = Instant::now();
    while std::fs::read_dir(dir.join("frames")).map_or(0, |d| d.count()) < 3 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no frames appeared"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["interrupted"], true);
    assert_eq!(summary["status"], "interrupted");
    let frames: Vec<_> = std::fs::read_dir(dir.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(frames.len() >= 3);
    for f in &frames {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            name.starts_with("frame_") && name.ends_with(".vtp"),
            "stray file {name}"
        );
        let doc = std::fs::read_to_string(f).unwrap();
        let parsed = roxmltree::Document::parse(&doc).unwrap();
        let piece = parsed
            .descendants()
            .find(|n| n.has_tag_name("Piece"))
            .unwrap();
        assert_eq!(piece.attribute("NumberOfPoints"), Some("40000"), "{name}");
    }
    let pvd = std::fs::read_to_string(dir.join("frames.pvd")).unwrap();
    let series = roxmltree::Document::parse(&pvd).unwrap();
    assert_eq!(
        series
            .descendants()
            .filter(|n| n.has_tag_name("DataSet"))
            .count(),
        frames.len()
    );
    assert_eq!(summary["frames"].as_u64().unwrap() as usize, frames.len());
    let _ = std::fs::remove_dir_all(&dir);
}
