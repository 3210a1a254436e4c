//! The run directory owns itself: one run at a time holds its lock, an
//! earlier run is replaced only when asked (`--force`) and only once the new
//! solver exists, and temporary files a killed run left behind are removed.

use crate::error::{CliError, input};
use crate::output::write_atomic;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// The lock file inside a run directory; it holds the owner's process id.
pub const LOCK_FILE: &str = ".sph-lock";

/// Files of a run that mark a directory as holding one.
const RUN_FILES: [&str; 5] = [
    "summary.json",
    "scene.toml",
    "frames.pvd",
    "checkpoint.sph",
    "probes.csv",
];

/// A run directory held, by an advisory lock, for as long as this value
/// lives (the operating system releases it when the process ends, however
/// it ends).
#[derive(Debug)]
pub struct RunDir {
    path: PathBuf,
    _lock: File,
}

impl RunDir {
    /// Creates `path` (and `path/frames`) if needed and takes its lock.
    ///
    /// Another process holding it is an input error naming that process.
    pub fn claim(path: &Path) -> Result<Self, CliError> {
        std::fs::create_dir_all(path.join("frames")).map_err(|e| {
            input(format!(
                "--out {}: cannot create the output directory: {e}; choose a writable --out",
                path.display()
            ))
        })?;
        let lock_path = path.join(LOCK_FILE);
        let mut lock = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&lock_path)
            .map_err(|e| {
                input(format!(
                    "--out {}: cannot open the lock file {}: {e}; choose a writable --out",
                    path.display(),
                    lock_path.display()
                ))
            })?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut owner = String::new();
                let _ = lock.read_to_string(&mut owner);
                let owner = owner.trim();
                let who = if owner.is_empty() {
                    "another process".to_owned()
                } else {
                    format!("another process ({owner})")
                };
                return Err(input(format!(
                    "--out {}: {who} is running into this directory; wait for it to end, or choose another --out",
                    path.display()
                )));
            }
            Err(TryLockError::Error(e)) => {
                return Err(input(format!(
                    "--out {}: cannot lock the run directory ({}): {e}; choose another --out",
                    path.display(),
                    lock_path.display()
                )));
            }
        }
        // The owner's id, for the message a second run prints.
        let _ = lock.set_len(0);
        let _ = lock.rewind();
        let _ = write!(lock, "pid {}", std::process::id());
        let _ = lock.sync_data();
        let dir = RunDir {
            path: path.to_owned(),
            _lock: lock,
        };
        dir.remove_temporaries();
        Ok(dir)
    }

    /// What of an earlier run the directory holds (its files, listed), or
    /// `None` when it holds none.
    pub fn earlier_run(&self) -> Option<String> {
        let mut found: Vec<String> = RUN_FILES
            .iter()
            .filter(|f| self.path.join(f).exists())
            .map(|f| (*f).to_owned())
            .collect();
        let frames = frame_files(&self.path.join("frames")).len();
        if frames > 0 {
            found.push(format!("{frames} frame file(s) in frames/"));
        }
        (!found.is_empty()).then(|| found.join(", "))
    }

    /// Refuses a directory that holds an earlier run unless `force`.
    pub fn check_reuse(&self, force: bool) -> Result<(), CliError> {
        match self.earlier_run() {
            Some(what) if !force => Err(input(format!(
                "--out {}: the directory holds an earlier run ({what}); give --force to replace it \
                 (it is replaced only once the new run's solver is built) or choose another --out",
                self.path.display()
            ))),
            _ => Ok(()),
        }
    }

    /// Checks that the run directory and its `frames/` take files.
    pub fn check_writable(&self) -> Result<(), CliError> {
        for dir in [self.path.clone(), self.path.join("frames")] {
            let probe = dir.join(".sph-write-test");
            write_atomic(&probe, b"ok").map_err(|e| {
                input(format!(
                    "--out {}: {} is not writable: {e}; choose a writable --out",
                    self.path.display(),
                    dir.display()
                ))
            })?;
            let _ = std::fs::remove_file(&probe);
        }
        Ok(())
    }

    /// Removes an earlier run's files: its frames, series, summary, resolved
    /// scene and checkpoint; files that are not a run's are left alone.
    pub fn clear_earlier_run(&self) -> Result<(), CliError> {
        let mut doomed: Vec<PathBuf> = frame_files(&self.path.join("frames"));
        doomed.extend(RUN_FILES.iter().map(|f| self.path.join(f)));
        for f in doomed {
            match std::fs::remove_file(&f) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => {
                    return Err(CliError::Run(format!(
                        "cannot remove the earlier run's {}: {e}",
                        f.display()
                    )));
                }
            }
        }
        Ok(())
    }

    /// Removes the temporary files (`.NAME.tmp-PID`) that a run killed
    /// mid-write left; only the lock's owner may, so none is another run's.
    fn remove_temporaries(&self) {
        for dir in [self.path.clone(), self.path.join("frames")] {
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                if is_temporary(&name) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }
}

/// Whether `name` is one of [`write_atomic`]'s temporary names.
fn is_temporary(name: &str) -> bool {
    name.starts_with('.')
        && name
            .rsplit_once(".tmp-")
            .is_some_and(|(_, pid)| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
}

/// The frame files (`frame_*.vtp`, `frame_*.csv`) in `dir`.
fn frame_files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    entries
        .flatten()
        .filter(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.starts_with("frame_") && (name.ends_with(".vtp") || name.ends_with(".csv"))
        })
        .map(|e| e.path())
        .collect()
}

/// A scene name made safe as one path component: letters, digits, `-`,
/// `_` and `.` kept, every other character `_`, no leading dot (so neither
/// `..` nor a hidden name), at most 100 characters, never empty.
pub fn safe_name(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .take(100)
        .collect();
    while s.starts_with('.') {
        s.replace_range(0..1, "_");
    }
    if s.trim_matches('_').is_empty() {
        s = "scene".to_owned();
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn safe_names_are_one_plain_component() {
        for (name, safe) in [
            ("dam-break-2d", "dam-break-2d"),
            ("../../x", "_._.._x"),
            ("/etc/passwd", "_etc_passwd"),
            ("..", "_."),
            ("a b/c", "a_b_c"),
            ("", "scene"),
            ("///", "scene"),
            ("C:\\x", "C__x"),
        ] {
            assert_eq!(safe_name(name), safe, "{name}");
            let s = safe_name(name);
            assert!(!s.contains('/') && !s.contains('\\') && !s.starts_with('.'));
            assert_eq!(Path::new(&s).components().count(), 1);
        }
        assert_eq!(safe_name(&"x".repeat(500)).len(), 100);
    }

    #[test]
    fn temporary_names_are_recognised() {
        assert!(is_temporary(".frame_000010.vtp.tmp-4242"));
        assert!(is_temporary(".summary.json.tmp-1"));
        assert!(!is_temporary("frame_000010.vtp"));
        assert!(!is_temporary(".sph-lock"));
        assert!(!is_temporary(".x.tmp-"));
        assert!(!is_temporary(".x.tmp-12a"));
    }
}
