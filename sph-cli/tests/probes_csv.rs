//! Contract (issue 17, point 5): a scene's probes are written to the run
//! directory's `probes.csv`: a header naming each probe's kind, position
//! and unit, then one row per sample (time, step, readings) at the set
//! interval, the first at step 0; samples never shorten a step. A resumed
//! run continues the file from its checkpoint, rows a killed run wrote past
//! it cut, so the file is byte for byte the uninterrupted run's (serial);
//! a file cut shorter than the checkpoint's rows is exit 2 naming it.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::common::{sph, stderr, temp_dir};
use std::path::{Path, PathBuf};

/// dam-break-2d with a sensor on the back wall and a gauge in the
/// column, sampled every 2 ms.
fn scene(dir: &Path) -> PathBuf {
    let text = sph::scenes::builtin("dam-break-2d").unwrap().replace(
        "[output]\nevery = 100",
        "[output]\nevery = 10\nprobe_interval = 0.002",
    );
    assert!(
        text.contains("probe_interval"),
        "the scene's [output] moved"
    );
    let text = format!(
        "{text}\n[[probe]]\nname = \"P1\"\nkind = \"pressure\"\nposition = [0.0, 0.02]\n\
         \n[[probe]]\nname = \"H1\"\nkind = \"height\"\nposition = [0.05, 0.0]\nlength = 0.3\n"
    );
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("probed.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(scene: &Path, out: &Path, stop: &[&str]) -> std::process::Output {
    let mut args = vec![
        "run",
        scene.to_str().unwrap(),
        "--backend",
        "serial",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(stop);
    sph(&args)
}

fn resume(out: &Path, until: &str) -> std::process::Output {
    sph(&[
        "run",
        "--resume",
        out.to_str().unwrap(),
        "--until",
        until,
        "--quiet",
    ])
}

#[test]
fn probes_csv_has_a_header_and_a_row_per_interval() {
    let dir = temp_dir("probes_csv_rows");
    let scene = scene(&dir);
    let out = dir.join("run");
    let o = run(&scene, &out, &["--until", "0.02"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let comments: Vec<&str> = text.lines().filter(|l| l.starts_with('#')).collect();
    assert_eq!(comments.len(), 3, "{text}");
    assert!(
        comments[1].starts_with("# P1: pressure at (0, 0.02) m; P1 in Pa"),
        "{text}"
    );
    assert!(
        comments[2].starts_with("# H1: height gauge from (0.05, 0) m, 0.3 m up"),
        "{text}"
    );
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some("time,step,P1,P1_fraction,H1"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 11, "t = 0, 0.002, ..., 0.02:\n{text}");
    for (k, r) in rows.iter().enumerate() {
        let due = 0.002 * k as f64;
        // The first step at or past each sample time (steps are ~1e-4 s).
        assert!(
            r[0] >= due - 1e-9 && r[0] < due + 5e-4,
            "row {k} at t = {}",
            r[0]
        );
        assert!(k == 0 || r[1] > rows[k - 1][1], "steps increase");
        assert!((0.0..=1.0).contains(&r[3]), "a fraction: {}", r[3]);
    }
    assert_eq!((rows[0][0], rows[0][1]), (0.0, 0.0));
    // At rest the column is 0.2 m high. (The sensor's pressure rings as
    // the weakly compressible column, released at rest density, takes its
    // weight: tests/hydrostatic_tank.rs checks sensors in a settled tank.)
    assert!(
        (rows[0][4] - 0.2).abs() < 2.5e-3,
        "the gauge at t = 0: {}",
        rows[0][4]
    );
    assert!(rows.iter().all(|r| r.iter().all(|v| v.is_finite())));
}

#[test]
fn a_resumed_run_continues_probes_csv() {
    let dir = temp_dir("probes_csv_resume");
    let scene = scene(&dir);
    let whole = dir.join("whole");
    let o = run(&scene, &whole, &["--until", "0.02"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let want = std::fs::read(whole.join("probes.csv")).unwrap();
    let part = dir.join("part");
    let o = run(&scene, &part, &["--steps", "75"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A killed run may have written rows past its checkpoint.
    let csv = part.join("probes.csv");
    let mut text = std::fs::read(&csv).unwrap();
    let kept = text.len();
    text.extend_from_slice(b"0.5,9999,1,1,1\n0.6,10000,");
    std::fs::write(&csv, &text).unwrap();
    let o = resume(&part, "0.02");
    assert!(o.status.success(), "{}", stderr(&o));
    let got = std::fs::read(&csv).unwrap();
    assert!(got.len() > kept, "the resumed run added rows");
    assert!(
        got == want,
        "probes.csv after resume differs from the whole run's"
    );
    // Cut shorter than the checkpoint's rows: refused, named.
    let o = run(&scene, &part, &["--until", "0.01", "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(&csv, b"# cut\n").unwrap();
    let o = sph(&[
        "run",
        "--resume",
        part.to_str().unwrap(),
        "--until",
        "0.02",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("probes.csv holds 6 bytes, but the checkpoint's samples take"),
        "{e}"
    );
}
