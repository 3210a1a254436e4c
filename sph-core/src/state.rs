//! The state a solver resumes from: everything a step reads that an
//! earlier step wrote.

use crate::{ParameterError, Real, StepStats};
use nalgebra::SVector;

/// A solver's state between two steps, in the solver's **internal particle
/// order** (`ids[k]` is the id of slot `k`), with every value in `f64`.
///
/// The CPU backends compute the order of their sums from the internal
/// order, so restoring it, and the `f32` values (exact in `f64`), makes a
/// resumed run bitwise identical to one that was never stopped. It is what
/// [`Solver::save_state`](crate::Solver::save_state) returns and
/// [`Solver::restore_state`](crate::Solver::restore_state) takes;
/// [`checkpoint`](crate::checkpoint) writes it to a file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolverState<const D: usize> {
    /// Simulated time.
    pub time: f64,
    /// The statistics of the latest step (with its totals: steps, guard
    /// activations, smallest and largest dt).
    pub stats: StepStats,
    /// The id of each slot: a permutation of `0..n`.
    pub ids: Vec<u32>,
    /// Positions.
    pub positions: Vec<SVector<f64, D>>,
    /// Velocities.
    pub velocities: Vec<SVector<f64, D>>,
    /// Masses.
    pub masses: Vec<f64>,
    /// Densities (the continuity equation's state, or the latest summation).
    pub densities: Vec<f64>,
    /// Pressures.
    pub pressures: Vec<f64>,
    /// The fields a scheme carries from step to step, field-major (the
    /// relaxation's weights; DFSPH's density-solve then divergence-solve
    /// pressure stiffnesses); empty for schemes without any.
    pub carried: Vec<f64>,
}

/// A [`SolverState`]'s particle values in a solver's own precision `T`
/// ([`SolverState::values_in`]), in the state's slot order.
#[derive(Clone, Debug, PartialEq)]
pub struct StateValues<T: Real, const D: usize> {
    /// Positions.
    pub positions: Vec<SVector<T, D>>,
    /// Velocities.
    pub velocities: Vec<SVector<T, D>>,
    /// Masses.
    pub masses: Vec<T>,
    /// Densities.
    pub densities: Vec<T>,
    /// Pressures.
    pub pressures: Vec<T>,
    /// The scheme's carried field (empty where it has none).
    pub carried: Vec<T>,
}

impl<const D: usize> SolverState<D> {
    /// Every particle value in `T`, where each one is a `T` number exactly
    /// ([`Real::exactly`]); otherwise the error that the state was saved by
    /// a solver of another precision: a state saved in `f64` does not
    /// resume an `f32` solver, whose steps would not be the ones saved.
    pub fn values_in<T: Real>(&self) -> Result<StateValues<T, D>, ParameterError> {
        let not_exact = || {
            ParameterError::plain(
                "state",
                &format!(
                    "holds values that are not {} numbers: it was saved by a solver of another precision",
                    T::NAME
                ),
            )
        };
        let scalars = |v: &[f64]| {
            v.iter()
                .map(|&x| T::exactly(x))
                .collect::<Option<Vec<T>>>()
                .ok_or_else(not_exact)
        };
        let vectors = |v: &[SVector<f64, D>]| {
            v.iter()
                .map(|x| {
                    let mut t = SVector::<T, D>::zeros();
                    for k in 0..D {
                        t[k] = T::exactly(x[k])?;
                    }
                    Some(t)
                })
                .collect::<Option<Vec<_>>>()
                .ok_or_else(not_exact)
        };
        Ok(StateValues {
            positions: vectors(&self.positions)?,
            velocities: vectors(&self.velocities)?,
            masses: scalars(&self.masses)?,
            densities: scalars(&self.densities)?,
            pressures: scalars(&self.pressures)?,
            carried: scalars(&self.carried)?,
        })
    }

    /// Number of particles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether there are no particles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// Checks that the state fits a solver of `n` particles whose scheme
    /// carries `fields` per-particle fields (field-major, `fields * n`
    /// values): every array of its length, the ids a permutation, every
    /// value finite and the masses and densities positive.
    pub fn check(&self, n: usize, fields: usize) -> Result<(), ParameterError> {
        let name = "state";
        if self.len() != n {
            return Err(ParameterError::plain(
                name,
                &format!(
                    "holds {} particles, the scene {n}: it belongs to another scene",
                    self.len()
                ),
            ));
        }
        let lengths = [
            ("positions", self.positions.len()),
            ("velocities", self.velocities.len()),
            ("masses", self.masses.len()),
            ("densities", self.densities.len()),
            ("pressures", self.pressures.len()),
        ];
        for (what, len) in lengths {
            if len != n {
                return Err(ParameterError::plain(
                    name,
                    &format!("{what}: {len} values for {n} particles"),
                ));
            }
        }
        if self.carried.len() != fields * n {
            return Err(ParameterError::plain(
                name,
                &if fields == 0 {
                    "carries a field that this scene's scheme does not have".to_owned()
                } else {
                    format!(
                        "carried: {} values, the scheme carries {fields} per particle ({} for {n} particles)",
                        self.carried.len(),
                        fields * n
                    )
                },
            ));
        }
        let mut seen = vec![false; n];
        for &id in &self.ids {
            match seen.get_mut(id as usize) {
                Some(s) if !*s => *s = true,
                _ => {
                    return Err(ParameterError::plain(
                        name,
                        &format!("ids: {id} is repeated or not below {n}"),
                    ));
                }
            }
        }
        let vectors = self.positions.iter().chain(&self.velocities);
        if !vectors.flat_map(|v| v.iter()).all(|x| x.is_finite()) {
            return Err(ParameterError::plain(
                name,
                "a position or velocity is not finite",
            ));
        }
        let mut scalars = self.pressures.iter().chain(&self.carried);
        if !scalars.all(|x| x.is_finite()) {
            return Err(ParameterError::plain(
                name,
                "a pressure or carried value is not finite",
            ));
        }
        let positive = self.masses.iter().chain(&self.densities);
        if !positive.copied().all(|x| x.is_finite() && x > 0.0) {
            return Err(ParameterError::plain(
                name,
                "a mass or density is not a finite number > 0",
            ));
        }
        if !(self.time.is_finite() && self.time >= 0.0) {
            return Err(ParameterError::new(
                name,
                "time must be finite and >= 0",
                self.time,
            ));
        }
        Ok(())
    }
}
