//! Contract: the scheme layer's iteration construct works the same on
//! every backend. The relaxation test scheme (`SchemeKind::Relaxation`:
//! per-particle weights relaxed by Richardson's iteration until the
//! weighted summed density equals the rest density) converges on every
//! backend to its tolerance, in the same number of iterations as serial
//! (within one: f32 rounding may cross the tolerance an iteration apart),
//! to weights within 1e-4 of serial's; a warm start needs one iteration;
//! a tolerance out of reach stops at the maximum count.

use super::backends;
use sph::core::Solver;
use sph::core::model::{SchemeKind, Setup};
use sph::cpu::{CpuSolver, Serial};
use sph::{Backend, Precision};
use sph_test_support::scenes::relaxation_block;

fn relaxation(tolerance: f64, max_iterations: u32) -> SchemeKind {
    SchemeKind::Relaxation {
        tolerance,
        max_iterations,
    }
}

/// Two steps of the relaxation on `subject`: the iterations of each, the
/// densities and the weights after them.
fn run(subject: &backends::Subject, scheme: SchemeKind) -> ([u32; 2], Vec<f64>, Vec<f64>) {
    let s = relaxation_block();
    match (subject.builder.backend, subject.builder.precision) {
        (Backend::Gpu, _) => {
            let mut setup = Setup::<f32, 2>::new(&s).unwrap();
            setup.model.scheme = scheme;
            let ctx = subject.builder.gpu_context.clone().unwrap();
            let mut gpu =
                sph::gpu::GpuSolver::from_setup(setup, ctx, sph::gpu::NeighbourMode::Lists)
                    .unwrap();
            let a = gpu.step().unwrap().iterations;
            let b = gpu.step().unwrap().iterations;
            (
                [a, b],
                gpu.snapshot().unwrap().densities,
                gpu.carried().unwrap(),
            )
        }
        (_, Precision::F32) => {
            let mut setup = Setup::<f32, 2>::new(&s).unwrap();
            setup.model.scheme = scheme;
            let mut cpu = CpuSolver::from_setup(setup, Serial).unwrap();
            let a = cpu.step().unwrap().iterations;
            let b = cpu.step().unwrap().iterations;
            ([a, b], cpu.snapshot().unwrap().densities, cpu.carried())
        }
        (_, Precision::F64) => {
            let mut setup = Setup::<f64, 2>::new(&s).unwrap();
            setup.model.scheme = scheme;
            let mut cpu = CpuSolver::from_setup(setup, Serial).unwrap();
            let a = cpu.step().unwrap().iterations;
            let b = cpu.step().unwrap().iterations;
            ([a, b], cpu.snapshot().unwrap().densities, cpu.carried())
        }
    }
}

fn mean_error(densities: &[f64]) -> f64 {
    densities.iter().map(|r| (r - 1000.0).abs()).sum::<f64>() / (1000.0 * densities.len() as f64)
}

#[test]
fn the_iteration_converges_alike_on_every_backend() {
    let tolerance = 1e-4;
    let subjects = backends::all();
    let (reference, rho, weights) = run(&subjects[0], relaxation(tolerance, 500));
    eprintln!(
        "{}: {reference:?} iterations, mean density error {:.3e}",
        subjects[0].label,
        mean_error(&rho)
    );
    assert!(reference[0] > 1 && reference[0] < 500);
    assert_eq!(reference[1], 1, "the warm start converges at once");
    for subject in &subjects[1..] {
        let (its, rho, w) = run(subject, relaxation(tolerance, 500));
        let dw = w
            .iter()
            .zip(&weights)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{}: {its:?} iterations, mean density error {:.3e}, weights within {dw:.3e} of serial",
            subject.label,
            mean_error(&rho)
        );
        assert!(
            its[0].abs_diff(reference[0]) <= 1,
            "{}: {} iterations against {}",
            subject.label,
            its[0],
            reference[0]
        );
        assert_eq!(its[1], 1, "{}: warm start", subject.label);
        assert!(mean_error(&rho) <= tolerance * 1.01, "{}", subject.label);
        assert!(dw < 1e-4, "{}: weights {dw:e} from serial's", subject.label);
    }
}

#[test]
fn the_iteration_stops_at_its_maximum_on_every_backend() {
    for subject in backends::all() {
        let (its, _, w) = run(&subject, relaxation(1e-12, 7));
        assert_eq!(its, [7, 7], "{}", subject.label);
        assert!(
            w.iter().all(|w| w.is_finite() && *w > 0.0),
            "{}",
            subject.label
        );
    }
}
