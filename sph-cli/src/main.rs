//! The `sph` command line.
//!
//! `sph scenes` lists the built-in scenes; `sph run SCENE` runs one (or a
//! TOML file) and writes a run directory that ParaView opens (DESIGN section
//! 8); `sph render RUN_DIR` draws it to PNG frames and an animated GIF.
//! Exit codes: 0 success, 2 invalid input, 1 a run that failed, 128 + the
//! signal's number for a run interrupted by SIGINT (130), SIGTERM (143) or
//! SIGHUP (129).

mod bench;
mod chart;
mod cli;
mod error;
mod guard_watch;
mod locate;
mod memory_check;
mod output;
mod overrides;
mod progress;
mod render;
mod report;
mod resume;
mod run;
mod run_dir;
mod run_loop;
mod scene_source;
mod signals;
mod toml_error;

use clap::Parser;
use std::process::ExitCode;

/// Writes a line to stderr; a closed stderr is not worth a panic.
pub fn note(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

fn main() -> ExitCode {
    // A bug must still not show the user a backtrace: one line instead (the
    // process then exits with Rust's panic status, 101).
    std::panic::set_hook(Box::new(|info| {
        note(&format!("internal error (please report it): {info}"));
    }));
    let cli = match cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help and version to stdout with exit 0, usage
            // errors to stderr; map the latter to our input-error code.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli.command.execute() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            note(&format!("error: {e}"));
            ExitCode::from(e.exit_code())
        }
    }
}
