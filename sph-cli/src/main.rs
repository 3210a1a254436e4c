//! The `sph` command line (the work is in the `sph_cli` library).
//!
//! `sph scenes` lists the built-in scenes; `sph run SCENE` runs one (or a
//! TOML file) and writes a run directory that ParaView opens (DESIGN section
//! 8); `sph render RUN_DIR` draws it to PNG frames and an animated GIF.
//! Exit codes: 0 success, 2 invalid input, 1 a run that failed, 128 + the
//! signal's number for a run interrupted by SIGINT (130), SIGTERM (143) or
//! SIGHUP (129).

fn main() -> std::process::ExitCode {
    sph_cli::main()
}
