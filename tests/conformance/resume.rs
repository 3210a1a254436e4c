//! Contract: a run resumed from a checkpoint takes the steps the run that
//! wrote it would have taken. On the CPU (serial and rayon, f32 and f64,
//! summation and continuity density, DFSPH, and a scheme that carries a
//! field from step to step) the resumed state is bitwise the uninterrupted
//! one, and a
//! serial checkpoint resumes on rayon alike; on the GPU, whose neighbour
//! order depends on atomics, positions agree within `GPU_TOLERANCE` of the
//! smoothing length. The state goes through the checkpoint file's bytes
//! (`Checkpoint::encode`, `checkpoint::decode`) on the way.

use super::backends::{self, Subject};
use sph::core::checkpoint::{self, AnyState, Checkpoint};
use sph::core::model::{SchemeKind, Setup};
use sph::core::scene::Scene;
use sph::core::{Solver, SolverState};
use sph::cpu::{CpuSolver, Rayon, Serial};
use sph::{Backend, Precision, SolverBuilder};

/// Steps before the checkpoint, and after it.
const BEFORE: u64 = 30;
const AFTER: u64 = 30;

/// GPU: the resumed run's positions within this fraction of h of the
/// uninterrupted run's after `AFTER` steps (measured on lavapipe:
/// dam-break-2d 2.4e-5, hydrostatic-2d 1.5e-6).
const GPU_TOLERANCE: f64 = 1e-3;

/// GPU, DFSPH: as [`GPU_TOLERANCE`] for dam-break-2d-dfsph, whose
/// tolerance-stopped solves carry rounding differences from step to step
/// far more than WCSPH's steps do (serial f32 against serial f64 of the
/// 800-particle dam break: 1.5e-4 h after 20 steps with the Chebyshev
/// acceleration, 2.4e-4 h with plain Jacobi; the GPU's sums change order
/// from run to run). On lavapipe (2026-12-22, ten runs of the same
/// binary) 2.1e-3 to 1.36e-2 h, median 5.7e-3 h (within 1e-3 with plain
/// Jacobi): the earlier bound of 1e-2, set on one run's 3.7e-3, failed
/// two runs in ten. The bound is twice the largest of the ten.
const GPU_DFSPH_TOLERANCE: f64 = 3e-2;

/// The state through a checkpoint file's bytes.
fn through_file<const D: usize>(state: SolverState<D>) -> SolverState<D> {
    let bytes = Checkpoint {
        scene: String::new(),
        backend: "test".into(),
        precision: "test".into(),
        state: AnyState::new(state).unwrap(),
        run: Vec::new(),
    }
    .encode();
    checkpoint::decode(&bytes)
        .unwrap()
        .state
        .get::<D>()
        .unwrap()
        .clone()
}

/// `AFTER` steps of an uninterrupted solver from `make`, and of one built
/// afresh that resumes the first's state after `BEFORE` steps.
fn resumed_and_not(
    mut make: impl FnMut() -> Box<dyn Solver<2>>,
) -> (SolverState<2>, SolverState<2>) {
    let mut whole = make();
    whole.steps(BEFORE, None).unwrap();
    let saved = through_file(whole.save_state().unwrap());
    whole.steps(AFTER, None).unwrap();
    let mut resumed = make();
    resumed.restore_state(&saved).unwrap();
    resumed.steps(AFTER, None).unwrap();
    (whole.save_state().unwrap(), resumed.save_state().unwrap())
}

fn scenes() -> Vec<(&'static str, Scene)> {
    // dam-break-2d: summation density, density-map walls, CFL steps;
    // hydrostatic-2d: continuity density with diffusion, damping;
    // dam-break-2d-dfsph: DFSPH's three carried fields (warm starts and
    // the relaxation's power iteration).
    vec![
        ("dam-break-2d", backends::builtin("dam-break-2d")),
        ("hydrostatic-2d", backends::builtin("hydrostatic-2d")),
        (
            "dam-break-2d-dfsph",
            backends::builtin("dam-break-2d-dfsph"),
        ),
    ]
}

fn cpu_subjects() -> Vec<Subject> {
    backends::every_precision()
        .into_iter()
        .filter(|s| s.builder.backend != Backend::Gpu)
        .collect()
}

#[test]
fn cpu_resume_is_bitwise() {
    for (name, scene) in scenes() {
        for subject in cpu_subjects() {
            let (whole, resumed) = resumed_and_not(|| subject.builder.build::<2>(&scene).unwrap());
            assert_eq!(whole.stats.step, BEFORE + AFTER);
            assert!(
                whole == resumed,
                "{name} on {}: resumed state differs",
                subject.label
            );
        }
    }
}

#[test]
fn a_serial_checkpoint_resumes_on_rayon_bitwise() {
    for precision in [Precision::F32, Precision::F64] {
        let scene = backends::builtin("dam-break-2d");
        let serial = SolverBuilder::new(Backend::Serial, precision);
        let rayon = SolverBuilder::new(Backend::Rayon, precision).threads(2);
        let mut whole = serial.build::<2>(&scene).unwrap();
        whole.steps(BEFORE, None).unwrap();
        let saved = through_file(whole.save_state().unwrap());
        whole.steps(AFTER, None).unwrap();
        let mut resumed = rayon.build::<2>(&scene).unwrap();
        resumed.restore_state(&saved).unwrap();
        resumed.steps(AFTER, None).unwrap();
        assert!(
            whole.save_state().unwrap() == resumed.save_state().unwrap(),
            "{precision:?}: serial to rayon differs"
        );
    }
}

#[test]
fn a_carried_field_resumes_bitwise() {
    let scene = sph_test_support::scenes::relaxation_block();
    let scheme = SchemeKind::Relaxation {
        tolerance: 1e-4,
        max_iterations: 500,
    };
    let (whole, resumed) = resumed_and_not(|| {
        let mut setup = Setup::<f32, 2>::new(&scene).unwrap();
        setup.model.scheme = scheme;
        Box::new(CpuSolver::from_setup(setup, Rayon::with_threads(2).unwrap()).unwrap())
    });
    assert!(!whole.carried.is_empty());
    assert!(whole == resumed, "relaxation: resumed state differs");
    let (whole, resumed) = resumed_and_not(|| {
        let mut setup = Setup::<f64, 2>::new(&scene).unwrap();
        setup.model.scheme = scheme;
        Box::new(CpuSolver::from_setup(setup, Serial).unwrap())
    });
    assert!(whole == resumed, "relaxation f64: resumed state differs");
}

#[test]
fn a_state_of_another_precision_or_scene_is_refused() {
    let scene = backends::builtin("dam-break-2d");
    let f64_state = SolverBuilder::new(Backend::Serial, Precision::F64)
        .build::<2>(&scene)
        .unwrap()
        .save_state()
        .unwrap();
    let mut f32_solver = SolverBuilder::new(Backend::Serial, Precision::F32)
        .build::<2>(&scene)
        .unwrap();
    let before = f32_solver.save_state().unwrap();
    let err = f32_solver
        .restore_state(&f64_state)
        .unwrap_err()
        .to_string();
    assert!(err.contains("another precision"), "{err}");
    assert!(
        f32_solver.save_state().unwrap() == before,
        "a refused state changed the solver"
    );
    let other = backends::builtin("seed-2");
    let mut small = SolverBuilder::new(Backend::Serial, Precision::F64)
        .build::<2>(&other)
        .unwrap();
    let err = small.restore_state(&f64_state).unwrap_err().to_string();
    assert!(err.contains("another scene"), "{err}");
}

#[test]
fn gpu_resume_agrees_within_tolerance() {
    let Some(gpu) = backends::all()
        .into_iter()
        .find(|s| s.builder.backend == Backend::Gpu)
    else {
        return;
    };
    for (name, scene) in scenes() {
        let (whole, resumed) = resumed_and_not(|| gpu.builder.build::<2>(&scene).unwrap());
        assert_eq!(resumed.stats.step, BEFORE + AFTER);
        let by_id = |s: &SolverState<2>| {
            let mut x = vec![nalgebra::Vector2::zeros(); s.len()];
            for (k, &id) in s.ids.iter().enumerate() {
                x[id as usize] = s.positions[k];
            }
            x
        };
        let (a, b) = (by_id(&whole), by_id(&resumed));
        let dx = a
            .iter()
            .zip(&b)
            .map(|(p, q)| (p - q).norm())
            .fold(0.0, f64::max);
        let h = scene.physics.smoothing_length;
        eprintln!("gpu {name}: resumed positions within {:.3e} h", dx / h);
        let tolerance = if scene.physics.pressure.is_state_equation() {
            GPU_TOLERANCE
        } else {
            GPU_DFSPH_TOLERANCE
        };
        assert!(dx < tolerance * h, "gpu {name}: {:.3e} h", dx / h);
    }
}
