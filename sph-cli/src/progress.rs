//! Progress: a bar on a terminal, periodic log lines otherwise, nothing
//! with `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Reports how far a run is.
#[derive(Debug)]
pub enum Progress {
    /// `--quiet`.
    Silent,
    /// A terminal: an indicatif bar over simulated time.
    Bar(ProgressBar),
    /// Not a terminal: a line every few seconds.
    Log {
        /// When the last line was written.
        last: Instant,
    },
}

/// Resolution of the bar over simulated time.
const TICKS: u64 = 10_000;

impl Progress {
    /// The right kind for stderr.
    pub fn new(quiet: bool) -> Self {
        if quiet {
            Progress::Silent
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template("{bar:30} {percent:>3}% {msg} ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            Progress::Bar(bar)
        } else {
            Progress::Log {
                last: Instant::now(),
            }
        }
    }

    /// Reports `fraction` done, at step `step`, time `t`, with throughput
    /// and what else the scheme reports (`extra`, may be empty).
    pub fn update(&mut self, fraction: f64, step: u64, t: f64, rate: f64, extra: &str) {
        let msg = format!("t = {t:.4e}  step {step}  {rate:.3e} particle-steps/s{extra}");
        match self {
            Progress::Silent => {}
            Progress::Bar(b) => {
                b.set_position((fraction.clamp(0.0, 1.0) * TICKS as f64) as u64);
                b.set_message(msg);
            }
            Progress::Log { last } => {
                if last.elapsed() >= Duration::from_secs(5) {
                    crate::note(&format!(
                        "[{:5.1}%] {msg}",
                        100.0 * fraction.clamp(0.0, 1.0)
                    ));
                    *last = Instant::now();
                }
            }
        }
    }

    /// Ends the bar (or writes a last line).
    pub fn finish(&mut self, line: &str) {
        match self {
            Progress::Silent => {}
            Progress::Bar(b) => {
                b.finish_and_clear();
                crate::note(line);
            }
            Progress::Log { .. } => crate::note(line),
        }
    }
}
