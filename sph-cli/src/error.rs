//! Errors of the command line, with their exit codes.

use std::fmt;

/// What went wrong, and so which exit code the process returns.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: scene file, `--set`, arguments, output directory (exit 2).
    Input(String),
    /// The run itself failed, e.g. `Unstable` (exit 1).
    Run(String),
    /// Stopped by a signal (its number); the run directory is complete up
    /// to there (exit 128 + the number: 130 SIGINT, 143 SIGTERM, 129 SIGHUP).
    Interrupted(i32, String),
}

impl CliError {
    /// 2 for input errors, 1 for failed runs, 128 + the signal's number
    /// for interrupted ones.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Run(_) => 1,
            CliError::Interrupted(sig, _) => crate::signals::exit_status(*sig),
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Run(m) | CliError::Interrupted(_, m) => f.write_str(m),
        }
    }
}

impl std::error::Error for CliError {}

/// `Input` from anything displayable.
pub fn input(message: impl fmt::Display) -> CliError {
    CliError::Input(message.to_string())
}
