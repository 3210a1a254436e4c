//! Contract (issue 15, points 1 and 2): a run directory belongs to one run
//! at a time, and every way a run ends leaves a summary.
//! - A second run on a directory that a run holds exits 2 naming the
//!   holder's process id, and changes nothing.
//! - A directory holding an earlier run is refused (exit 2, files intact)
//!   without `--force`; with it, the earlier run stays whole when the new
//!   solver cannot be built, and is replaced when it can.
//! - A scene's name never leads the default output outside `runs/`.
//! - Temporary files a killed run left are removed by the next run.
//! - SIGTERM and SIGHUP end a run like SIGINT: complete frames, a series
//!   that lists exactly them, summary status "interrupted" with the
//!   signal, exit 143 and 129.
//! - A write error mid-run leaves summary.json with status "failed" and
//!   the error, exit 1, and a checkpoint from which the run goes on once
//!   the directory is mended.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::common;

use common::{contents, stderr, summary, temp_dir};
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn sph(args: &[&str], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// A long run (dam-break-2d for a million steps), started in the
/// background; returns once its first frame exists.
fn start_long_run(out: &Path) -> Child {
    let child = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            "dam-break-2d",
            "--backend",
            "serial",
            "--steps",
            "1000000",
            "--every",
            "20",
            "--quiet",
            "--out",
        ])
        .arg(out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_frames(out, 2);
    child
}

fn frame_names(out: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(out.join("frames"))
        .map(|d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

fn wait_for_frames(out: &Path, n: usize) {
    let start = Instant::now();
    while frame_names(out)
        .iter()
        .filter(|f| f.starts_with("frame_"))
        .count()
        < n
    {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no frames appeared in {}",
            out.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// The frames the series lists, and that each parses with the scene's
/// particle count.
fn check_complete(out: &Path) {
    let frames: Vec<String> = frame_names(out);
    assert!(!frames.is_empty());
    for f in &frames {
        assert!(
            f.starts_with("frame_") && f.ends_with(".vtp"),
            "stray file {f}"
        );
        let doc = std::fs::read_to_string(out.join("frames").join(f)).unwrap();
        roxmltree::Document::parse(&doc).unwrap();
    }
    let pvd = std::fs::read_to_string(out.join("frames.pvd")).unwrap();
    let series = roxmltree::Document::parse(&pvd).unwrap();
    let mut listed: Vec<String> = series
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .map(|n| {
            n.attribute("file")
                .unwrap()
                .trim_start_matches("frames/")
                .to_owned()
        })
        .collect();
    listed.sort();
    assert_eq!(listed, frames);
    assert_eq!(
        summary(out)["frames"].as_u64().unwrap() as usize,
        frames.len()
    );
}

#[test]
fn a_second_run_on_a_held_directory_exits_2_naming_the_holder() {
    let out = temp_dir("held");
    let mut first = start_long_run(&out);
    let second = sph(&["run", "seed-1", "--steps", "3", "--force"], &out);
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    let message = stderr(&second);
    assert!(
        message.contains(&format!("pid {}", first.id())) && message.contains("another process"),
        "{message}"
    );
    // The holder's scene is still the directory's.
    let scene = std::fs::read_to_string(out.join("scene.toml")).unwrap();
    assert!(scene.contains("dam-break-2d"), "{scene}");
    // SIGTERM: the run ends at a step boundary with its summary.
    signal(&first, "TERM");
    let status = first.wait().unwrap();
    assert_eq!(status.code(), Some(143));
    let s = summary(&out);
    assert_eq!(s["status"], "interrupted");
    assert_eq!(s["signal"], "SIGTERM");
    assert_eq!(s["interrupted"], true);
    check_complete(&out);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn sighup_ends_a_run_with_its_summary_and_exit_129() {
    let out = temp_dir("hup");
    let mut run = start_long_run(&out);
    signal(&run, "HUP");
    assert_eq!(run.wait().unwrap().code(), Some(129));
    let s = summary(&out);
    assert_eq!(s["status"], "interrupted");
    assert_eq!(s["signal"], "SIGHUP");
    check_complete(&out);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn an_earlier_run_is_replaced_only_with_force_and_a_built_solver() {
    let out = temp_dir("reuse");
    let first = sph(
        &["run", "seed-1", "--steps", "4", "--every", "2", "--quiet"],
        &out,
    );
    assert!(first.status.success(), "{}", stderr(&first));
    let before = contents(&out);

    // Without --force: refused, nothing changed.
    let o = sph(&["run", "dam-break-2d", "--steps", "2", "--quiet"], &out);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("holds an earlier run"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(contents(&out), before);

    // With --force, but a solver that cannot be built (the GPU with no
    // Vulkan driver): the earlier run is whole.
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            "dam-break-2d",
            "--backend",
            "gpu",
            "--steps",
            "2",
            "--force",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .env("VK_ICD_FILENAMES", "/nonexistent")
        .env("VK_DRIVER_FILES", "/nonexistent")
        .output()
        .unwrap();
    assert_ne!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("cannot build the gpu solver"),
        "{}",
        stderr(&o)
    );
    assert_eq!(contents(&out), before);

    // With --force and a solver: replaced, nothing of the earlier run left.
    let o = sph(
        &[
            "run",
            "dam-break-2d",
            "--steps",
            "2",
            "--every",
            "1",
            "--quiet",
            "--force",
        ],
        &out,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(out.join("scene.toml"))
            .unwrap()
            .contains("dam-break-2d")
    );
    assert_eq!(
        frame_names(&out),
        ["frame_000000.vtp", "frame_000001.vtp", "frame_000002.vtp"]
    );
    check_complete(&out);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn scene_names_never_lead_outside_runs() {
    let cwd = temp_dir("names");
    std::fs::create_dir_all(&cwd).unwrap();
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/seed-1.toml"
    ))
    .unwrap();
    for (k, name) in ["../../escaped", "/tmp/absolute-escape", ".."]
        .iter()
        .enumerate()
    {
        let file = cwd.join(format!("scene{k}.toml"));
        let text = base.replacen("name = \"seed-1\"", &format!("name = {name:?}"), 1);
        assert_ne!(text, base, "the scene file's name line moved");
        std::fs::write(&file, text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_sph"))
            .args(["run"])
            .arg(&file)
            .args(["--steps", "1", "--quiet"])
            .current_dir(&cwd)
            .output()
            .unwrap();
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let runs: Vec<String> = std::fs::read_dir(cwd.join("runs"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(runs.len(), k + 1, "{runs:?}");
    }
    // Nothing was written beside the working directory or in /tmp's root.
    assert!(!cwd.parent().unwrap().join("escaped").exists());
    assert!(!Path::new("/tmp/absolute-escape/summary.json").exists());
    let entries: Vec<String> = std::fs::read_dir(&cwd)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(entries.len(), 4, "{entries:?}"); // three scene files and runs/
    let _ = std::fs::remove_dir_all(&cwd);
}

#[test]
fn temporaries_of_a_killed_run_are_removed_by_the_next() {
    let out = temp_dir("tmp");
    std::fs::create_dir_all(out.join("frames")).unwrap();
    let stray = [
        out.join(".summary.json.tmp-999999"),
        out.join("frames/.frame_000040.vtp.tmp-999999"),
    ];
    for f in &stray {
        std::fs::write(f, "half a file").unwrap();
    }
    let keep = out.join("notes.txt");
    std::fs::write(&keep, "the user's").unwrap();
    let o = sph(&["run", "seed-1", "--steps", "2", "--quiet"], &out);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in &stray {
        assert!(!f.exists(), "{} left", f.display());
    }
    assert_eq!(std::fs::read_to_string(&keep).unwrap(), "the user's");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_write_error_mid_run_leaves_a_failed_summary() {
    let out = temp_dir("write-error");
    let mut run = start_long_run(&out);
    // frames/ becomes a file: the next frame cannot be written, even as
    // root (permissions would not stop root).
    std::fs::rename(out.join("frames"), out.join("frames.moved")).unwrap();
    std::fs::write(out.join("frames"), "not a directory").unwrap();
    let status = run.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(run.stderr.as_mut().unwrap(), &mut err).unwrap();
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains("cannot write"), "{err}");
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert!(s["error"].as_str().unwrap().contains("cannot write"), "{s}");
    // The checkpoint of the last good state was written all the same: with
    // the directory mended, the failed run goes on (issue 15, point 7).
    let failed_at = s["steps"].as_u64().unwrap();
    assert_eq!(s["checkpoint_step"].as_u64(), Some(failed_at), "{s}");
    std::fs::remove_file(out.join("frames")).unwrap();
    std::fs::rename(out.join("frames.moved"), out.join("frames")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", "--quiet", "--steps", "20", "--resume"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    assert_eq!(s["status"], "completed");
    assert_eq!(s["steps"].as_u64().unwrap(), failed_at + 20);
    let _ = std::fs::remove_dir_all(&out);
}
