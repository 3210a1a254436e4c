//! The `sph` command line, as a library: the binary's [`main`], and
//! [`load_scene`], the scene pipeline of `sph run` (parse, `--set`,
//! validate) for the fuzz targets and property tests.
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
mod probe_log;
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
use sph::core::scene::Scene;
use std::process::ExitCode;

/// What `sph run` does with a scene file's `text` before it builds a
/// solver: parse it, apply the `--set` overrides `sets`, validate. The
/// error is the message `sph run` prints (and exits 2 with), naming
/// `origin` as the file. A scene of more than `max_particles` particles is
/// refused before validation (which walks every particle), as `sph run`'s
/// memory check refuses one that does not fit. Never panics, whatever the
/// input.
pub fn load_scene(
    origin: &str,
    text: &str,
    sets: &[String],
    max_particles: u64,
) -> Result<Scene, String> {
    let size = |s: &Scene| {
        let n = s.particle_count();
        if n > max_particles {
            Err(error::input(format!(
                "{n} particles, more than {max_particles}"
            )))
        } else {
            Ok(())
        }
    };
    scene_source::load_text(origin, text, sets, &size)
        .map(|loaded| loaded.scene)
        .map_err(|e| e.to_string())
}

/// Writes a line to stderr; a closed stderr is not worth a panic.
pub fn note(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// The `sph` binary: parses the arguments, runs the command, and maps
/// the outcome to the exit code.
#[must_use]
pub fn main() -> ExitCode {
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
