//! Errors shared by every crate of the workspace.

use crate::scene::Problems;
use thiserror::Error;

/// A single parameter with a value it cannot take, for example a kernel built
/// with `h = 0`.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("{name}: {message}")]
pub struct ParameterError {
    /// The parameter's name.
    pub name: String,
    /// What is wrong and what is expected, with the offending value.
    pub message: String,
}

impl ParameterError {
    /// `name: message, got value`.
    #[must_use]
    pub fn new(name: &str, message: &str, got: f64) -> Self {
        Self {
            name: name.to_owned(),
            message: format!("{message}, got {}", crate::scene::short(got)),
        }
    }

    /// `name: message`, for problems that have no single value.
    #[must_use]
    pub fn plain(name: &str, message: &str) -> Self {
        Self {
            name: name.to_owned(),
            message: message.to_owned(),
        }
    }
}

/// Why a solver could not be built or could not go on.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SolverError {
    /// The scene has problems; each names its field.
    #[error("invalid scene:\n{0}")]
    InvalidScene(Problems),
    /// A parameter a backend derived or was given is out of range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The state stopped being finite or bounded. The run stops here; the
    /// state of the previous step is the last good one.
    #[error(
        "unstable at step {step}: particle {particle} has {quantity} = {value:e}; \
         reduce the time step (or use CFL stepping); or soften the equation of state \
         (weakly compressible scenes) or tighten the pressure solves' tolerances (DFSPH)"
    )]
    Unstable {
        /// The step that produced the bad value (the first step is 1).
        step: u64,
        /// The particle's id (its index in the scene's original order).
        particle: usize,
        /// Which quantity: `"position"`, `"velocity"`, `"density"`, ...
        quantity: &'static str,
        /// The offending value (NaN, infinite or out of bounds).
        value: f64,
    },
    /// A size exceeded what the backend can hold.
    #[error("capacity: {what} needs {needed}, but at most {limit} fit; {hint}")]
    Capacity {
        /// What ran out (particles, buffer bytes, ...).
        what: String,
        /// How much was needed.
        needed: u64,
        /// The most there is room for.
        limit: u64,
        /// What the user can do about it.
        hint: String,
    },
    /// The compute device failed, or cannot provide what is needed.
    #[error("device: {0}")]
    Device(String),
    /// The backend does not implement a choice the scene makes.
    #[error("unsupported: {0}")]
    Unsupported(String),
}
