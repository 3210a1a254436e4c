//! Problems found in a scene, each with the path of its field.

use std::fmt;

/// `v` as a reader wants it in a message: plain between 1e-4 and 1e9
/// (`0.25`, `1500`), otherwise in exponent form with the fewest digits
/// that give `v` back (`1e300`, not three hundred digits; `1.5e-7`).
///
/// # Example
/// ```
/// use sph_core::scene::short;
/// assert_eq!(short(1e300), "1e300");
/// assert_eq!(short(0.25), "0.25");
/// assert_eq!(short(-3.0e-9), "-3e-9");
/// ```
#[must_use]
pub fn short(v: f64) -> String {
    let a = v.abs();
    if !v.is_finite() || a == 0.0 || (1e-4..1e9).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// One problem: the field's path and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Dotted path with indices, e.g. `fluid[0].spacing`.
    pub path: String,
    /// What is wrong and what is expected, with the offending value.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// Every problem found, in field order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Problems(pub Vec<Problem>);

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, p) in self.0.iter().enumerate() {
            if k > 0 {
                writeln!(f)?;
            }
            write!(f, "  {p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Problems {}

impl Problems {
    /// Records a problem.
    pub fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.0.push(Problem {
            path: path.into(),
            message: message.into(),
        });
    }

    /// Whether nothing was found.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Requires `v` finite and > 0.
    pub fn positive(&mut self, path: &str, v: f64) {
        if !(v.is_finite() && v > 0.0) {
            self.push(path, format!("must be finite and > 0, got {}", short(v)));
        }
    }

    /// Requires `v` finite and >= 0.
    pub fn non_negative(&mut self, path: &str, v: f64) {
        if !(v.is_finite() && v >= 0.0) {
            self.push(path, format!("must be finite and >= 0, got {}", short(v)));
        }
    }

    /// Requires `v` finite and in `(0, 1]`.
    pub fn fraction(&mut self, path: &str, v: f64) {
        if !(v.is_finite() && v > 0.0 && v <= 1.0) {
            self.push(path, format!("must be in (0, 1], got {}", short(v)));
        }
    }

    /// Requires `v` to have `dim` finite entries (`dim` 0: the dimension is
    /// itself invalid, so only finiteness is checked).
    pub fn vector(&mut self, path: &str, v: &[f64], dim: usize) {
        if dim != 0 && v.len() != dim {
            self.push(
                path,
                format!(
                    "must have {dim} entries for a {dim}D scene, got {}",
                    v.len()
                ),
            );
        }
        for (k, x) in v.iter().enumerate() {
            if !x.is_finite() {
                self.push(
                    format!("{path}[{k}]"),
                    format!("must be finite, got {}", short(*x)),
                );
            }
        }
    }
}
