//! Contract: a state that stops being finite or bounded ends the run with
//! `SolverError::Unstable` naming the step, the particle and the quantity,
//! quickly, on every backend in every precision, and the state left
//! readable is the last good one: no NaN ever reaches a snapshot.

use super::backends::{self, builtin};
use sph::core::SolverError;
use sph::core::scene::{Scene, TimeStep};

fn seed_1_with_dt(dt: f64) -> Scene {
    let mut s = builtin("seed-1");
    s.time.step = TimeStep::Fixed { dt };
    s.boundary.guard = None;
    s
}

#[test]
fn far_too_large_dt_ends_unstable_with_step_and_particle() {
    for subject in backends::every_precision() {
        let precision = &subject.label;
        let scene = seed_1_with_dt(2.0);
        let mut solver = subject.builder.build::<2>(&scene).unwrap();
        let mut err = None;
        for _ in 0..100 {
            match solver.step() {
                Ok(_) => {}
                Err(e) => {
                    err = Some(e);
                    break;
                }
            }
        }
        let Some(SolverError::Unstable {
            step,
            particle,
            quantity,
            value,
        }) = err
        else {
            panic!("{precision:?}: expected Unstable within 100 steps, got {err:?}");
        };
        assert!(
            (1..=100).contains(&step) && particle < 100,
            "step {step}, particle {particle}"
        );
        assert!(
            ["position", "velocity", "density"].contains(&quantity),
            "{quantity}"
        );
        assert!(!value.is_finite() || value > 0.0);
        let message = SolverError::Unstable {
            step,
            particle,
            quantity,
            value,
        }
        .to_string();
        assert!(
            message.contains(&format!("step {step}"))
                && message.contains(&format!("particle {particle}")),
            "{message}"
        );
        // The last good state: finite, and at the step before the failure.
        let snap = solver.snapshot().unwrap();
        assert_eq!(snap.step, step - 1);
        assert!(
            snap.positions
                .iter()
                .chain(&snap.velocities)
                .all(|v| v.iter().all(|c| c.is_finite()))
        );
        assert!(
            snap.densities
                .iter()
                .chain(&snap.pressures)
                .all(|v| v.is_finite())
        );
        // And the solver stays stopped at the bad step, it does not go on.
        assert!(solver.step().is_err());
    }
}

#[test]
fn cfl_below_its_floor_is_unstable_not_a_crawl() {
    let mut scene = seed_1_with_dt(0.02);
    scene.time.step = TimeStep::Cfl {
        lambda_v: 0.4,
        lambda_f: 0.25,
        lambda_nu: 0.125,
        lambda_delta: 0.5,
        dt_min: 1.0,
        dt_max: 2.0,
    };
    for subject in backends::all() {
        let mut solver = subject.builder.build::<2>(&scene).unwrap();
        match solver.step() {
            Err(SolverError::Unstable {
                step: 1, quantity, ..
            }) => assert!(quantity.contains("CFL"), "{}: {quantity}", subject.label),
            other => panic!(
                "{}: expected Unstable at step 1, got {other:?}",
                subject.label
            ),
        }
    }
}
