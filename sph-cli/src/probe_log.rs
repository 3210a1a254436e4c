//! The run's `probes.csv` as it grows: when to sample, appending whole
//! rows, and the length a checkpoint records, to which a resumed run cuts
//! the file back.
//!
//! Samples are taken between steps and never shorten one, so probes leave
//! a run's trajectory as it was: with `output.probe_interval = dt`, the
//! sample of each multiple `k dt` is the state after the first step that
//! reaches it (its row gives that step's time); without it, after every
//! step. Step 0 is always sampled.

use crate::error::{CliError, input};
use crate::output::probes::{header, row};
use crate::output::write_atomic;
use serde::{Deserialize, Serialize};
use sph::core::scene::Scene;
use sph::core::{Solver, has_landed};
use std::fs::{File, OpenOptions};
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

/// The file's name in the run directory.
pub const PROBES_FILE: &str = "probes.csv";

/// What a checkpoint keeps of the probe log.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProbeRecord {
    /// The file's length up to the checkpoint's state.
    pub bytes: u64,
    /// The index `k` of the next sample time `k dt`.
    pub next: u64,
    /// The step of the latest sample.
    pub last_step: Option<u64>,
}

/// The open log of a run whose scene has probes.
#[derive(Debug)]
pub struct ProbeLog {
    path: PathBuf,
    file: File,
    interval: Option<f64>,
    record: ProbeRecord,
}

impl ProbeLog {
    /// The log of `scene`'s probes in `out`, or `None` without probes: a
    /// new one with its header where `record` has none (a new run), or the
    /// file cut back to `record`'s length (a resumed run).
    pub fn open(
        out: &Path,
        scene: &Scene,
        (backend, precision): (&str, &str),
        record: ProbeRecord,
    ) -> Result<Option<Self>, CliError> {
        if scene.probes.is_empty() {
            return Ok(None);
        }
        let path = out.join(PROBES_FILE);
        let cannot =
            |e: std::io::Error| CliError::Run(format!("cannot write {}: {e}", path.display()));
        let record = if record.bytes == 0 {
            let text = header(scene, backend, precision);
            write_atomic(&path, text.as_bytes()).map_err(cannot)?;
            ProbeRecord {
                bytes: text.len() as u64,
                ..ProbeRecord::default()
            }
        } else {
            let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            if len < record.bytes {
                return Err(input(format!(
                    "--resume {}: {} holds {len} bytes, but the checkpoint's samples take {}: the file \
                     was cut or replaced since, and the run cannot go on with its probe record (start \
                     it again without --resume, or restore the file)",
                    out.display(),
                    path.display(),
                    record.bytes
                )));
            }
            record
        };
        let file = OpenOptions::new().write(true).open(&path).map_err(cannot)?;
        // The rows past the checkpoint are written again as the run reaches
        // them.
        file.set_len(record.bytes).map_err(cannot)?;
        let mut log = Self {
            path,
            file,
            interval: scene.output.probe_interval,
            record,
        };
        log.file
            .seek(std::io::SeekFrom::End(0))
            .map_err(|e| log.error(&e))?;
        Ok(Some(log))
    }

    fn error(&self, e: &std::io::Error) -> CliError {
        CliError::Run(format!("cannot write {}: {e}", self.path.display()))
    }

    /// The time of the next sample (`None`: after every step).
    fn next_time(&self) -> Option<f64> {
        self.interval.map(|dt| self.record.next as f64 * dt)
    }

    /// Whether the state after step `step`, at `time` after steps of
    /// about `dt`, is due a sample (a state is sampled once).
    fn due(&self, step: u64, time: f64, dt: f64) -> bool {
        self.record.last_step != Some(step)
            && self.next_time().is_none_or(|t| has_landed(time, t, dt))
    }

    /// The most steps of about `dt` to take from `time` before the next
    /// sample is due (at least 1).
    pub fn steps_until_due(&self, time: f64, dt: f64) -> u64 {
        match self.next_time() {
            Some(t) if dt > 0.0 && t > time => (((t - time) / dt).floor() as u64).max(1),
            _ => 1,
        }
    }

    /// Samples `solver` if its state is due, appending the row.
    pub fn sample<const D: usize>(&mut self, solver: &mut dyn Solver<D>) -> Result<(), CliError> {
        let stats = solver.stats();
        let time = solver.time();
        if !self.due(stats.step, time, stats.dt) {
            return Ok(());
        }
        let readings = solver
            .probe()
            .map_err(|e| CliError::Run(format!("the probes failed: {e}")))?;
        let text = row(time, stats.step, &readings);
        self.file
            .write_all(text.as_bytes())
            .map_err(|e| self.error(&e))?;
        self.record.bytes += text.len() as u64;
        self.record.last_step = Some(stats.step);
        if let Some(dt) = self.interval {
            // One sample per step: a step past several sample times takes
            // the last of them.
            let passed = ((time / dt) * (1.0 + 1e-12)).floor() as u64;
            self.record.next = passed.max(self.record.next) + 1;
        }
        Ok(())
    }

    /// The record for a checkpoint, once the rows so far are on disk.
    pub fn record(&self) -> Result<ProbeRecord, CliError> {
        self.file.sync_data().map_err(|e| self.error(&e))?;
        Ok(self.record)
    }
}
