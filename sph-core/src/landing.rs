//! When a run has reached its target time: one tolerance for every backend.

/// The fraction of a step by which a run may fall short of its target
/// time and still count as having landed on it. Backends shorten their
/// last step to land on the target; the tolerance keeps round-off in the
/// accumulated time from asking for a vanishing extra step.
pub const LANDING_TOLERANCE: f64 = 1e-6;

/// Whether simulated time `time` has landed on `target`, for steps of
/// about `dt` (the latest step; 0 before the first): within
/// [`LANDING_TOLERANCE`] of a step below it, or past it.
///
/// # Example
/// ```
/// use sph_core::has_landed;
/// assert!(has_landed(0.1, 0.1, 1e-3));
/// assert!(has_landed(0.1 - 1e-10, 0.1, 1e-3), "a round-off short of it");
/// assert!(!has_landed(0.1 - 1e-5, 0.1, 1e-3), "a hundredth of a step short");
/// ```
#[must_use]
pub fn has_landed(time: f64, target: f64, dt: f64) -> bool {
    time >= target - LANDING_TOLERANCE * dt.max(f64::MIN_POSITIVE)
}
