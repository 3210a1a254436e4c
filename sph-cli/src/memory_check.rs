//! The memory a run needs against the memory the process may use, checked
//! before anything is allocated.
//!
//! What the process may use is the least of: the memory the kernel reports
//! available (`MemAvailable`), the room left under the control group's
//! limit (cgroup v2 `memory.max`, at every level, or v1
//! `memory.limit_in_bytes`), and the room left under the address-space
//! limit (`ulimit -v`). Where none of them can be read (not Linux), the
//! run goes ahead unchecked.

use crate::error::{CliError, input};
use sph::core::scene::Scene;
use sph::{Backend, Precision};
use std::path::{Path, PathBuf};

/// Memory the process may still use, and what sets that figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Available {
    /// Bytes.
    pub bytes: f64,
    /// What limits it, e.g. "MemAvailable in /proc/meminfo".
    pub source: String,
}

/// The least of the limits that can be read; `None` where none can.
pub fn available() -> Option<Available> {
    let mut found: Vec<Available> = Vec::new();
    if let Some(kb) = field_kb("/proc/meminfo", "MemAvailable:") {
        found.push(Available {
            bytes: kb * 1024.0,
            source: "MemAvailable in /proc/meminfo".to_owned(),
        });
    }
    found.extend(cgroup_v2());
    found.extend(cgroup_v1());
    found.extend(address_space());
    found.into_iter().min_by(|a, b| a.bytes.total_cmp(&b.bytes))
}

/// Refuses a run whose estimate exceeds what is available, with both
/// figures and what to do.
pub fn check(scene: &Scene, backend: Backend, precision: Precision) -> Result<(), CliError> {
    let Some(room) = available() else {
        return Ok(());
    };
    let need = sph::memory::estimate(scene, backend, precision);
    if need.host() <= room.bytes {
        return Ok(());
    }
    Err(input(format!(
        "the run needs about {} of memory ({} particles, {:.0} neighbours each: {} for the {backend} \
         solver, {} for its frames) but {} is available ({}); use fewer particles (fluid[k].counts) \
         or a coarser spacing{}, or give --skip-memory-check if you know better",
        bytes(need.host()),
        need.particles,
        need.neighbours,
        bytes(need.solver),
        bytes(need.output),
        bytes(room.bytes),
        room.source,
        if backend != Backend::Gpu && precision == Precision::F64 {
            ", or --precision f32"
        } else {
            ""
        }
    )))
}

/// `1.2 GiB`, `340 MiB`, `12 KiB`.
pub fn bytes(b: f64) -> String {
    const UNITS: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = b;
    let mut unit = 0;
    while v >= 1024.0 && unit + 1 < UNITS.len() {
        v /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{v:.0} B")
    } else {
        format!("{v:.1} {}", UNITS[unit])
    }
}

/// A `Key: value kB` line of a /proc file, in kB.
fn field_kb(path: &str, key: &str) -> Option<f64> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text.lines().find(|l| l.starts_with(key))?;
    line[key.len()..]
        .split_whitespace()
        .next()?
        .parse::<f64>()
        .ok()
}

/// A file holding one number (or `max`).
fn number(path: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(path).ok()?;
    text.trim().parse::<f64>().ok()
}

/// Room under cgroup v2 limits, at every level from the process's group
/// up to the root.
fn cgroup_v2() -> Vec<Available> {
    let Ok(groups) = std::fs::read_to_string("/proc/self/cgroup") else {
        return Vec::new();
    };
    let Some(rel) = groups.lines().find_map(|l| l.strip_prefix("0::")) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut dir = PathBuf::from("/sys/fs/cgroup").join(rel.trim_start_matches('/'));
    loop {
        if let (Some(max), Some(current)) = (
            number(&dir.join("memory.max")),
            number(&dir.join("memory.current")),
        ) {
            out.push(Available {
                bytes: (max - current).max(0.0),
                source: format!(
                    "the control group's limit, {} in {}",
                    bytes(max),
                    dir.join("memory.max").display()
                ),
            });
        }
        if dir == Path::new("/sys/fs/cgroup") || !dir.pop() {
            break;
        }
    }
    out
}

/// Room under a cgroup v1 memory limit.
fn cgroup_v1() -> Option<Available> {
    let dir = Path::new("/sys/fs/cgroup/memory");
    let max = number(&dir.join("memory.limit_in_bytes"))?;
    let used = number(&dir.join("memory.usage_in_bytes"))?;
    // "No limit" is a huge number, not a word, in v1.
    (max < 1e18).then(|| Available {
        bytes: (max - used).max(0.0),
        source: format!(
            "the control group's limit, {} in {}",
            bytes(max),
            dir.join("memory.limit_in_bytes").display()
        ),
    })
}

/// Room under the address-space limit (`ulimit -v`).
fn address_space() -> Option<Available> {
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    let soft = line["Max address space".len()..]
        .split_whitespace()
        .next()?
        .parse::<f64>()
        .ok()?;
    let used_kb = field_kb("/proc/self/status", "VmSize:")?;
    Some(Available {
        bytes: (soft - used_kb * 1024.0).max(0.0),
        source: format!("the address-space limit (ulimit -v) of {}", bytes(soft)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_print_in_binary_units() {
        assert_eq!(bytes(512.0), "512 B");
        assert_eq!(bytes(1536.0), "1.5 KiB");
        assert_eq!(bytes(6.0 * 1024.0 * 1024.0 * 1024.0), "6.0 GiB");
    }

    #[test]
    fn this_machine_reports_some_limit() {
        // On Linux at least MemAvailable is there.
        if cfg!(target_os = "linux") {
            let a = available().unwrap();
            assert!(a.bytes > 0.0, "{a:?}");
        }
    }
}
