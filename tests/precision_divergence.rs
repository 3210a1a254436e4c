//! Contract: f32 and f64 runs of the same scene start apart by rounding only
//! and diverge as the dynamics amplify it. seed-1 is violent: its lattice
//! starts at a tenth of the rest density (m = 0.1, h = 0.8, dx = 0.35), so
//! the linear EOS gives p = -90 everywhere and the block collapses into
//! clumps at speeds up to ~25, a chaotic flow in which rounding grows
//! exponentially. Measured on this machine (deterministic), max position
//! difference over particles, in units of h:
//!
//! | step       | 10     | 50     | 100    | 200    |
//! |------------|--------|--------|--------|--------|
//! | max dx / h | 7.3e-6 | 0.20   | 4.1    | 4.3    |
//! | the forces by lanes (2026-12-25) | 7.1e-6 | 0.26 | 3.0 | 5.1 |
//!
//! After 200 steps the centre of mass differs by 0.84 h (by lanes: 1.40
//! h). The mean density
//! is itself a chaotic statistic of the clumps: it differed by 0.7 % when
//! the forces summed in list order and by 5.1 % once they summed by lanes
//! (2026-12-25), while serial f32 with only its summation order changed
//! (reordering every 1, 2, 3, 5, 7, 11, 13 and 17 steps instead of 64)
//! spreads it over 8.99 to 11.84 about the shipped order's 9.50 (f64:
//! 10.01). The test bounds the early divergence at rounding level, the
//! late one by the container (trajectories decorrelate), the centre of
//! mass at a few times its measured value, and the f64 mean density by the
//! range the f32 ensemble spans.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use nalgebra::Vector2;
use sph::core::Snapshot;
use sph::core::scene::Scene;
use sph::{Backend, Precision, SolverBuilder};

fn centre(s: &Snapshot<2>) -> Vector2<f64> {
    s.positions.iter().sum::<Vector2<f64>>() / s.len() as f64
}

fn mean_density(s: &Snapshot<2>) -> f64 {
    s.densities.iter().sum::<f64>() / s.len() as f64
}

#[test]
fn seed_1_f32_against_f64_over_200_steps() {
    let scene = Scene::from_toml_str(sph::scenes::builtin("seed-1").unwrap()).unwrap();
    let h = scene.physics.smoothing_length;
    let mut a = SolverBuilder::new(Backend::Serial, Precision::F32)
        .build::<2>(&scene)
        .unwrap();
    let mut b = SolverBuilder::new(Backend::Serial, Precision::F64)
        .build::<2>(&scene)
        .unwrap();
    let mut table = Vec::new();
    for step in 1..=200u64 {
        a.step().unwrap();
        b.step().unwrap();
        if [10, 50, 100, 200].contains(&step) {
            let (sa, sb) = (a.snapshot().unwrap(), b.snapshot().unwrap());
            let dx = (0..sa.len())
                .map(|k| (sa.positions[k] - sb.positions[k]).norm())
                .fold(0.0, f64::max)
                / h;
            table.push((step, dx, sa, sb));
        }
    }
    for (step, dx, _, _) in &table {
        eprintln!("seed-1 f32 vs f64, step {step}: max |dx| = {dx:.3e} h");
    }
    // Step 10: rounding (f32 eps 6e-8) amplified by ten steps of a stiff
    // collapse stays far below a particle spacing (0.44 h).
    assert!(table[0].1 < 1e-3, "step 10: {:e} h", table[0].1);
    let (_, dx200, sa, sb) = &table[3];
    // Step 200: trajectories have decorrelated, bounded by the container
    // (diameter 2 R = 6.2 h).
    assert!(*dx200 < 6.3, "step 200: {dx200:e} h");
    let dc = (centre(sa) - centre(sb)).norm() / h;
    let drho = (mean_density(sa) - mean_density(sb)).abs() / mean_density(sb);
    eprintln!(
        "seed-1 f32 vs f64, step 200: centre of mass {dc:.3e} h, mean density {drho:.3e} relative"
    );
    assert!(dc < BOUND_CENTRE, "centre of mass differs by {dc:e} h");
    let ensemble: Vec<f64> = [1, 2, 3, 5, 7, 11, 13, 17]
        .map(|every| {
            let mut scene = scene.clone();
            scene.numerics.reorder_every = every;
            let mut s = SolverBuilder::new(Backend::Serial, Precision::F32)
                .build::<2>(&scene)
                .unwrap();
            for _ in 0..200 {
                s.step().unwrap();
            }
            mean_density(&s.snapshot().unwrap())
        })
        .into_iter()
        .chain([mean_density(sa)])
        .collect();
    let (low, high) = ensemble
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &m| {
            (l.min(m), h.max(m))
        });
    let rho = mean_density(sb);
    assert!(
        (low..=high).contains(&rho),
        "f64 mean density {rho} outside the f32 ensemble's {low} to {high}"
    );
}

/// Measured 0.84 h, and 1.40 h with the forces by lanes: the splash of a
/// chaotic collapse moves the centre of mass between runs; bounded at a few
/// particle spacings.
const BOUND_CENTRE: f64 = 2.0;
