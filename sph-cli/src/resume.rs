//! Checkpoints of a run (`RUN_DIR/checkpoint.sph`) and `sph run --resume`.
//!
//! A checkpoint ([`sph::core::checkpoint`]) holds the resolved scene, the
//! backend and precision, the solver's state and the [`RunRecord`]: the
//! frames written so far, the guard's record, where the run was to stop and
//! the time it has spent. It is written atomically after every
//! `--checkpoint-every`-th frame and at every ending, so it always
//! describes a state that the run directory's frames and series reach.

use crate::error::{CliError, input};
use crate::guard_watch::GuardWatch;
use crate::output::write_atomic;
use crate::probe_log::ProbeRecord;
use serde::{Deserialize, Serialize};
use sph::core::Solver;
use sph::core::checkpoint::{self, AnyState, Checkpoint};
use std::path::Path;

/// The checkpoint's file name in a run directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.sph";

/// Where a run is to stop, as the checkpoint keeps it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Target {
    /// At this simulated time.
    Time(f64),
    /// After this step (counted from the run's start).
    Step(u64),
}

/// What the run loop keeps besides the solver: enough to go on writing the
/// same frames, series, warnings and summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Frame formats (`vtk`, `csv`).
    pub formats: Vec<String>,
    /// Steps between frames.
    pub every: u64,
    /// Where the run was to stop.
    pub target: Target,
    /// The `.vtp` series: (time, path relative to the run directory).
    pub series: Vec<(f64, String)>,
    /// Frames written.
    pub frames: usize,
    /// The step of the latest frame.
    pub last_frame_step: Option<u64>,
    /// Wall time spent stepping, over every part of the run.
    pub stepping_s: f64,
    /// Steps taken by this run's solvers (resumed parts included).
    pub steps: u64,
    /// The guard's share per frame interval.
    pub guard: GuardWatch,
    /// The steps at which the run was resumed.
    pub resumed_at: Vec<u64>,
    /// The probe log up to this state (none before probes existed).
    #[serde(default)]
    pub probes: ProbeRecord,
}

/// Writes `solver`'s state and `record` to `out/checkpoint.sph`, atomically.
pub fn write<const D: usize>(
    out: &Path,
    solver: &dyn Solver<D>,
    meta: (&str, &str, &str),
    record: &RunRecord,
) -> Result<(), CliError> {
    let path = out.join(CHECKPOINT_FILE);
    let failed = |what: String| CliError::Run(format!("cannot write {}: {what}", path.display()));
    let state = solver.save_state().map_err(|e| failed(e.to_string()))?;
    let state = AnyState::new(state).ok_or_else(|| failed(format!("a {D}D state")))?;
    let run = serde_json::to_vec(record).map_err(|e| failed(e.to_string()))?;
    let (scene, backend, precision) = meta;
    let bytes = Checkpoint {
        scene: scene.to_owned(),
        backend: backend.to_owned(),
        precision: precision.to_owned(),
        state,
        run,
    }
    .encode();
    write_atomic(&path, &bytes).map_err(|e| failed(e.to_string()))
}

/// A run directory's checkpoint, read and checked.
#[derive(Debug)]
pub struct Resumed {
    /// The checkpoint.
    pub checkpoint: Checkpoint,
    /// Its run record.
    pub record: RunRecord,
}

/// Reads `dir/checkpoint.sph` and its record, and checks that it belongs
/// to `dir` (its scene is `dir/scene.toml`). Every problem is an input
/// error (exit 2) naming the file and what to do.
pub fn read(dir: &Path) -> Result<Resumed, CliError> {
    let path = dir.join(CHECKPOINT_FILE);
    let cannot = |why: String| {
        input(format!(
            "--resume {}: {}: {why}; the run cannot go on from it (start it again without --resume)",
            dir.display(),
            path.display()
        ))
    };
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(input(format!(
                "--resume {}: no {CHECKPOINT_FILE} there: {}",
                dir.display(),
                if dir.is_dir() {
                    "the directory holds no run that wrote a checkpoint"
                } else {
                    "no such directory"
                }
            )));
        }
        Err(e) => return Err(cannot(format!("cannot read it: {e}"))),
    };
    let checkpoint = checkpoint::decode(&bytes).map_err(|e| cannot(e.to_string()))?;
    let record: RunRecord = serde_json::from_slice(&checkpoint.run)
        .map_err(|e| cannot(format!("malformed: its run record: {e}")))?;
    let scene_path = dir.join("scene.toml");
    match std::fs::read_to_string(&scene_path) {
        Ok(text) if text == checkpoint.scene => {}
        Ok(_) => {
            return Err(cannot(format!(
                "it belongs to another run: its scene is not {}",
                scene_path.display()
            )));
        }
        Err(e) => return Err(cannot(format!("cannot read {}: {e}", scene_path.display()))),
    }
    Ok(Resumed { checkpoint, record })
}

/// Removes the frames a run wrote after its checkpoint's step (they are
/// written again, identically on the CPU, as the resumed run reaches them):
/// `frames/frame_NNNNNN.*` with `NNNNNN > step`.
pub fn remove_frames_after(dir: &Path, step: u64) -> Result<(), CliError> {
    let frames = dir.join("frames");
    let Ok(entries) = std::fs::read_dir(&frames) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let Some(number) = name
            .strip_prefix("frame_")
            .and_then(|rest| rest.split('.').next())
            .and_then(|n| n.parse::<u64>().ok())
        else {
            continue;
        };
        if number > step {
            std::fs::remove_file(entry.path()).map_err(|e| {
                CliError::Run(format!(
                    "cannot remove {} (written after the checkpoint): {e}",
                    entry.path().display()
                ))
            })?;
        }
    }
    Ok(())
}
