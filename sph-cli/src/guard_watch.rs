//! The non-penetration guard's share of particle-steps per frame interval,
//! and the warning (with advice fitting the scene) it earns above
//! [`GUARD_WARNING_SHARE`]. Kept in checkpoints, so that a resumed run
//! warns about the whole run.

use serde::{Deserialize, Serialize};
use sph::core::scene::{BoundaryModel, PressureSolver, Scene, TimeStep};

/// The share of particle-steps, over one frame interval, above which the
/// non-penetration guard's acting is reported as a warning: the guard is a
/// last resort, and a run that leans on it is not computing wall physics.
pub const GUARD_WARNING_SHARE: f64 = 0.10;

/// The guard's share of particle-steps per frame interval, and the warning
/// it earns above [`GUARD_WARNING_SHARE`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GuardWatch {
    activations: u64,
    step: u64,
    time: f64,
    /// Intervals over the threshold: (from, to, share).
    over: Vec<(f64, f64, f64)>,
}

impl GuardWatch {
    pub fn new() -> Self {
        GuardWatch {
            activations: 0,
            step: 0,
            time: 0.0,
            over: Vec::new(),
        }
    }

    /// Records the interval since the last call; the first one over the
    /// threshold is announced on stderr at once.
    pub fn interval(&mut self, stats: &sph::core::StepStats, particles: usize, scene: &Scene) {
        let steps = stats.step.saturating_sub(self.step);
        if steps > 0 && particles > 0 {
            let acted = stats.guard_activations.saturating_sub(self.activations);
            let share = acted as f64 / (steps as f64 * particles as f64);
            if share > GUARD_WARNING_SHARE {
                if self.over.is_empty() {
                    crate::note(&format!(
                        "warning: {}",
                        guard_warning(share, self.time, stats.time, scene)
                    ));
                }
                self.over.push((self.time, stats.time, share));
            }
        }
        self.activations = stats.guard_activations;
        self.step = stats.step;
        self.time = stats.time;
    }

    /// The summary's warning, if any interval was over the threshold.
    pub fn warning(&self, scene: &Scene) -> Option<String> {
        let worst =
            self.over
                .iter()
                .copied()
                .fold(None, |w: Option<(f64, f64, f64)>, x| match w {
                    Some(w) if w.2 >= x.2 => Some(w),
                    _ => Some(x),
                })?;
        Some(format!(
            "{} frame interval(s) over {:.0} %; the worst: {}",
            self.over.len(),
            100.0 * GUARD_WARNING_SHARE,
            guard_warning(worst.2, worst.0, worst.1, scene)
        ))
    }
}

/// What the guard's share says, with the advice that fits the scene.
fn guard_warning(share: f64, from: f64, to: f64, scene: &Scene) -> String {
    let mut advice = Vec::new();
    match scene.time.step {
        TimeStep::Fixed { dt } => {
            let c = scene.sound_speed();
            let h = scene.physics.smoothing_length;
            let cfl = 0.4 * h / c;
            if dt > cfl {
                advice.push(format!(
                    "the fixed time step dt = {dt:.3e} s is above the acoustic limit 0.4 h / c = {cfl:.3e} s \
                     (c = {c:.3e} m/s): use time.step = {{ type = \"cfl\" }} or a smaller dt"
                ));
            } else {
                advice.push(format!(
                    "use CFL time stepping (time.step = {{ type = \"cfl\" }}) in place of the fixed dt = {dt:.3e} s"
                ));
            }
        }
        TimeStep::Cfl { .. } => advice.push(match scene.physics.pressure {
            PressureSolver::StateEquation => {
                "lower time.step.lambda_f and lambda_v (smaller steps) or soften the equation of \
                 state (physics.eos.stiffness or sound_speed)"
            }
            PressureSolver::Dfsph { .. } => {
                "lower time.step.lambda_f and lambda_v (smaller steps) or tighten the pressure \
                 solves (physics.pressure.max_density_error and max_divergence_error)"
            }
        }
        .to_owned()),
    }
    match scene.boundary.model {
        BoundaryModel::Penalty { stiffness, .. } => advice.push(format!(
            "stiffen the penalty walls (boundary.model.stiffness = {stiffness:.3e}) or use \
             boundary.model = {{ type = \"density-map\" }}"
        )),
        BoundaryModel::None => advice.push(
            "give the walls a model (boundary.model = { type = \"density-map\" }): without one only \
             the guard keeps the fluid in"
                .to_owned(),
        ),
        BoundaryModel::DensityMap { .. } => {}
    }
    format!(
        "the non-penetration guard acted on {:.1} % of particle-steps between t = {from:.4e} s and \
         t = {to:.4e} s: particles are pushed through the walls and the guard, a last resort, \
         holds them; near the walls the result is not physics. To fix: {}",
        100.0 * share,
        advice.join("; or ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn builtin(name: &str) -> Scene {
        let text = sph::scenes::builtin(name).unwrap_or_else(|| panic!("no scene {name}"));
        Scene::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Contract: the advice fits the scene's pressure solver: an equation
    /// of state to soften only where there is one.
    #[test]
    fn the_advice_names_the_pressure_solvers_own_settings() {
        let wcsph = guard_warning(0.2, 0.0, 0.1, &builtin("dam-break-2d"));
        assert!(wcsph.contains("physics.eos.stiffness"), "{wcsph}");
        let dfsph = guard_warning(0.2, 0.0, 0.1, &builtin("dam-break-2d-dfsph"));
        assert!(
            dfsph.contains("physics.pressure.max_density_error"),
            "{dfsph}"
        );
        assert!(!dfsph.contains("equation of state"), "{dfsph}");
    }
}
