//! Helpers the sph-cli test modules share: the binary, temporary run
//! directories, and what a run leaves.

#![allow(dead_code)] // each test module uses its own share
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `sph ARGS`, waited for.
pub fn sph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .unwrap()
}

/// A fresh, empty path under the temporary directory, unique to this
/// process and `name`.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The process's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `dir/summary.json`, parsed.
pub fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Every file under `dir` with its contents, sorted: a directory's state
/// (the lock file aside: whoever takes the lock writes its id there).
pub fn contents(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut all = Vec::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().is_some_and(|n| n != ".sph-lock") {
                let bytes = std::fs::read(&p).unwrap();
                all.push((p, bytes));
            }
        }
    }
    all.sort();
    all
}

/// Whether a GPU is here (a notice, or a failure where the GPU is
/// required, where it is not).
pub fn gpu_here() -> bool {
    sph_test_support::gpu::or_skip(sph::gpu::GpuContext::new(), "the sph-cli GPU tests").is_some()
}
