//! Contract: every malformed or invalid scene file makes `sph run` exit 2
//! with a message that names the file, where in it (line and column) and
//! the field (inside tagged tables too), in a readable length (long lines
//! cut, numbers short), and never panics; a file that is not UTF-8 is
//! named with the offset of its first bad byte.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use std::process::Command;

const GOOD: &str = include_str!("../../sph-core/tests/data/minimal_2d.toml");

fn replace(from: &str, to: &str) -> String {
    assert!(
        GOOD.contains(from),
        "test set-up: `{from}` not in the scene"
    );
    GOOD.replacen(from, to, 1)
}

/// (what, file text, fragments the message must contain).
fn cases() -> Vec<(&'static str, String, Vec<&'static str>)> {
    vec![
        (
            "syntax error",
            replace("counts = [4, 4]", "counts = [4, 4"),
            vec!["line 8", "missing comma"],
        ),
        (
            "unknown key",
            replace("spacing = 0.1", "spcing = 0.1"),
            vec!["line 8, column 1", "unknown field `spcing`"],
        ),
        (
            "wrong type",
            replace("spacing = 0.1", "spacing = \"0.1\""),
            vec!["line 8, column 11", "expected f64"],
        ),
        (
            "negative h",
            replace("smoothing_length = 0.2", "smoothing_length = -0.2"),
            vec![
                "physics.smoothing_length (line 11, column 20)",
                "must be finite and > 0, got -0.2",
            ],
        ),
        (
            "zero spacing",
            replace("spacing = 0.1", "spacing = 0.0"),
            vec!["fluid[0].spacing (line 8, column 11)", "got 0"],
        ),
        (
            "empty fluid",
            replace(
                "[[fluid]]\norigin = [0.1, 0.1]\ncounts = [4, 4]\nspacing = 0.1\n",
                "fluid = []\n",
            ),
            vec!["fluid (line", "at least one block"],
        ),
        (
            "fluid outside container",
            replace("origin = [0.1, 0.1]", "origin = [1.8, 0.1]"),
            vec!["fluid[0] (line", "outside the boundary geometry"],
        ),
        (
            "unknown kernel",
            replace("density = \"cubic-spline\"", "density = \"gaussian\""),
            vec!["line 14", "unknown variant `gaussian`"],
        ),
        (
            "singular density kernel",
            replace("density = \"cubic-spline\"", "density = \"viscosity\""),
            vec!["physics.kernels.density (line 14", "singular"],
        ),
        (
            "NaN",
            replace("rest_density = 1000.0", "rest_density = nan"),
            vec!["physics.rest_density (line 12", "NaN"],
        ),
        (
            "vector of wrong length",
            replace("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81, 0.0]"),
            vec!["physics.gravity (line 13", "2 entries"],
        ),
        (
            "dimension 1",
            replace("dimension = 2", "dimension = 1"),
            vec!["dimension (line 3", "must be 2 or 3"],
        ),
        (
            "zero dt",
            replace("dt = 1e-4", "dt = 0.0"),
            vec!["time.step.dt (line 24, column 31)", "> 0"],
        ),
        (
            "missing table",
            GOOD[..GOOD.find("[time]").unwrap()].to_string(),
            vec!["missing field `time`"],
        ),
        (
            "unknown EOS",
            replace("type = \"tait\"", "type = \"stiffened-gas\""),
            vec!["line 15", "unknown variant `stiffened-gas`"],
        ),
        (
            "bad gamma",
            replace("gamma = 7.0", "gamma = 0.0"),
            vec!["physics.eos.gamma (line 15", "[1, 20]"],
        ),
        (
            "negative counts",
            replace("counts = [4, 4]", "counts = [-4, 4]"),
            vec!["line 7", "expected u64"],
        ),
        (
            "negative radius",
            replace(
                "model = { type = \"density-map\" }",
                "model = { type = \"penalty\", stiffness = 1.0, particle_radius = -1.0 }",
            ),
            vec!["boundary.model.particle_radius (line 20", "> 0"],
        ),
        (
            "not TOML at all",
            "\u{0}\u{1}binary garbage ][".to_string(),
            vec!["line 1"],
        ),
        ("empty file", String::new(), vec!["missing field"]),
        (
            "wrong type inside a tagged table",
            replace(
                "model = { type = \"density-map\" }",
                "model = { type = \"penalty\", stiffness = \"x\", particle_radius = 0.1 }",
            ),
            vec![
                "boundary.model.stiffness (line 20",
                "invalid type: string \"x\"",
            ],
        ),
        (
            "two identical blocks",
            replace(
                "[[fluid]]\norigin = [0.1, 0.1]\ncounts = [4, 4]\nspacing = 0.1\n",
                "[[fluid]]\norigin = [0.1, 0.1]\ncounts = [4, 4]\nspacing = 0.1\n\
                 [[fluid]]\norigin = [0.1, 0.1]\ncounts = [4, 4]\nspacing = 0.1\n",
            ),
            vec![
                "fluid[1] (line",
                "overlaps fluid[0]",
                "on top of each other",
            ],
        ),
        (
            "coincident particles",
            replace("spacing = 0.1", "spacing = 1e-300"),
            vec!["fluid[0].spacing (line 8", "would coincide"],
        ),
        (
            "a number of 300 digits",
            replace("smoothing_length = 0.2", "smoothing_length = -1e300"),
            vec!["got -1e300"],
        ),
        (
            "a line of 3 MB",
            format!("{GOOD}\nfoo = [{}]\n", "1, ".repeat(1_000_000)),
            vec!["unknown field `foo`", "..."],
        ),
    ]
}

#[test]
fn every_invalid_scene_file_is_exit_2_with_a_located_message() {
    let dir = std::env::temp_dir().join(format!("sph-cli-invalid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = cases();
    assert!(cases.len() >= 15);
    for (k, (what, text, fragments)) in cases.iter().enumerate() {
        let file = dir.join(format!("case{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_sph"))
            .args([
                "run",
                file.to_str().unwrap(),
                "--steps",
                "1",
                "--quiet",
                "--out",
            ])
            .arg(dir.join("out"))
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{what}: exit {:?}\n{e}",
            o.status.code()
        );
        assert!(
            !e.contains("panicked") && !e.contains("RUST_BACKTRACE"),
            "{what}: panicked\n{e}"
        );
        assert!(
            e.contains(file.to_str().unwrap()),
            "{what}: message does not name the file\n{e}"
        );
        for f in fragments {
            assert!(e.contains(f), "{what}: message lacks `{f}`\n{e}");
        }
        assert!(e.len() < 2000, "{what}: {} bytes of message", e.len());
        assert!(!e.contains("0000000000"), "{what}: a long number\n{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_file_that_is_not_utf8_gives_the_byte_offset() {
    let dir = std::env::temp_dir().join(format!("sph-cli-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("latin1.toml");
    let mut bytes = GOOD.as_bytes().to_vec();
    let at = GOOD.find("name").unwrap() + 8;
    bytes.insert(at, 0xE9); // a Latin-1 e-acute
    std::fs::write(&file, &bytes).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sph"))
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&format!("offset {at}")) && e.contains("not UTF-8"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
