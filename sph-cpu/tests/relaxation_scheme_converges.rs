//! Contract: the scheme layer's iteration construct repeats its group
//! until the convergence measure reaches the tolerance or the maximum
//! count, on the relaxation test scheme (`SchemeKind::Relaxation`): the
//! weighted summed density of a block of fluid in a tank relaxes to the
//! rest density within the tolerance, the reported iterations are those
//! the residual needed, a warm start needs fewer, serial and rayon agree
//! bitwise, and a tolerance out of reach stops at the maximum.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph_core::Solver;
use sph_core::model::{SchemeKind, Setup};
use sph_cpu::{CpuSolver, Rayon, Serial};
use sph_test_support::scenes::relaxation_block;

/// The test scene (`sph_test_support::scenes::relaxation_block`) with the
/// relaxation scheme.
fn setup(tolerance: f64, max_iterations: u32) -> Setup<f64, 2> {
    let mut setup = Setup::new(&relaxation_block()).unwrap();
    setup.model.scheme = SchemeKind::Relaxation {
        tolerance,
        max_iterations,
    };
    setup
}

fn mean_error(densities: &[f64], rho0: f64) -> f64 {
    densities.iter().map(|r| (r - rho0).abs()).sum::<f64>() / (rho0 * densities.len() as f64)
}

#[test]
fn weighted_density_relaxes_to_the_rest_density() {
    let mut solver = CpuSolver::from_setup(setup(1e-4, 500), Serial).unwrap();
    let rho0 = 1000.0;
    let before = mean_error(&solver.snapshot().unwrap().densities, rho0);
    assert_eq!(
        solver.scheme_outline(),
        [
            "reorder",
            "neighbours",
            "weighted density",
            "relax[update weights, weighted density]",
            "commit"
        ]
    );
    let first = solver.step().unwrap();
    let after = mean_error(&solver.snapshot().unwrap().densities, rho0);
    eprintln!(
        "relaxation: mean density error {before:.3e} -> {after:.3e} in {} iterations",
        first.iterations
    );
    assert!(before > 0.02, "the block's surface starts short: {before}");
    assert!(after <= 1e-4, "{after}");
    assert!(first.iterations > 1 && first.iterations < 500);
    // Warm start: the weights carry over; nothing moved, so one iteration.
    let second = solver.step().unwrap();
    assert_eq!(second.iterations, 1);
    assert!(solver.carried().iter().all(|w| w.is_finite() && *w > 0.0));
}

#[test]
fn iteration_stops_at_the_maximum_and_rayon_agrees() {
    let mut serial = CpuSolver::from_setup(setup(1e-12, 7), Serial).unwrap();
    let mut rayon =
        CpuSolver::from_setup(setup(1e-12, 7), Rayon::with_threads(3).unwrap()).unwrap();
    let (a, b) = (serial.step().unwrap(), rayon.step().unwrap());
    assert_eq!((a.iterations, b.iterations), (7, 7));
    let bits = |w: Vec<f64>| -> Vec<u64> { w.iter().map(|w| w.to_bits()).collect() };
    assert_eq!(bits(serial.carried()), bits(rayon.carried()));
}
