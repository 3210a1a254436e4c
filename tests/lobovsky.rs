//! Contract (validation, issue 17 point 6): the Lobovsky et al. (2014) dam
//! break (`dam-break-lobovsky`, WCSPH, and `dam-break-lobovsky-dfsph`, H =
//! 0.3 m, H/40 spacings) against the experiments
//! (`sph::validation::lobovsky`, whose docs state the comparison): the
//! surge front's mean relative error over 1 <= T <= 2.5, and per wall
//! sensor the share of the experimental samples from the first arrival to
//! T = 7 at which the 2 ms moving average of the simulated pressure lies
//! inside the 2.5-97.5 % band, and whether the first impact peak does.
//! The targets: front <= 5 %, each sensor >= 70 % in the band,
//! each first peak inside it.
//!
//! In CI (H/40, rayon f64, bitwise serial) the front's target holds
//! (measured 3.1 % WCSPH, 4.6 % DFSPH) and the water reaches sensors 1-3
//! within 0.1 of the experiments' arrival T (measured within 0.04), sensor
//! 4 within 0.25 (DFSPH's run-up reaches it 0.19 early); the sensors'
//! targets are not met (docs/validation.md: 15-35 % in the band, most
//! first peaks 1.5 to 3 times the band's top), and CI holds them against
//! regression: at least 5 % in the band (below the shares' round-off
//! scatter), peaks below 4 times the band's top. The ignored study
//! runs H/40 and H/80 on both schemes, and H/160 on WCSPH, and asserts the
//! issue's targets.

#![allow(clippy::unwrap_used, clippy::print_stderr)] // a test reports

use sph::core::scene::Scene;
use sph::validation::lobovsky::{self, Comparison};
use sph::{Backend, Precision, SolverBuilder};

fn builtin(name: &str) -> Scene {
    Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap()
}

/// Runs `scene` on rayon f64 (bitwise serial) to T = 7 and compares,
/// printing every figure (and the unfiltered pressure's beside them).
pub fn measure(scene: &Scene, label: &str) -> Comparison {
    let start = std::time::Instant::now();
    let mut solver = SolverBuilder::new(Backend::Rayon, Precision::F64)
        .build::<2>(scene)
        .unwrap();
    let record = lobovsky::record(solver.as_mut(), scene, lobovsky::SENSOR_END).unwrap();
    let g = -scene.physics.gravity[1];
    let c = lobovsky::compare(&record, g, lobovsky::FILTER_S);
    let raw = lobovsky::compare(&record, g, 0.0);
    eprintln!(
        "{label}: {} particles, {} steps in {:.1} s; front error {:.2} %",
        solver.len(),
        solver.stats().step,
        start.elapsed().as_secs_f64(),
        100.0 * c.front_error
    );
    for (k, (s, r)) in c.sensors.iter().zip(&raw.sensors).enumerate() {
        eprintln!(
            "  sensor {}: arrival T {:.3} (simulated {:.3}); in band {:.1} % (raw {:.1} %) of {}; \
             first peak {:.3} (raw {:.3}), band {:.3}-{:.3}, median {:.3}: {}",
            k + 1,
            s.arrival,
            s.simulated_arrival,
            100.0 * s.in_band,
            100.0 * r.in_band,
            s.samples,
            s.peak,
            r.peak,
            s.band_peak.0,
            s.band_peak.1,
            s.median_peak,
            if s.peak_in_band() {
                "inside"
            } else {
                "outside"
            }
        );
    }
    c
}

/// The least share of a sensor's samples in the band CI accepts at H/40:
/// below the shares' round-off scatter (the lowest measured 6.9 %).
const MIN_IN_BAND: f64 = 0.05;

/// CI's bounds: the front's target, the arrivals, and the sensors held
/// against regression.
fn hold(c: &Comparison, label: &str) {
    assert!(
        c.front_error <= 0.05,
        "{label}: front error {:.2} %",
        100.0 * c.front_error
    );
    for (k, s) in c.sensors.iter().enumerate() {
        // The run-up reaches the highest sensor early on DFSPH (0.19).
        let arrival = if k == 3 { 0.25 } else { 0.1 };
        assert!(
            (s.simulated_arrival - s.arrival).abs() <= arrival,
            "{label}: sensor {} arrives at T {:.3}, the experiments at {:.3}",
            k + 1,
            s.simulated_arrival,
            s.arrival
        );
        // The share in the band is known only to about a factor 2 at
        // H/40: after the impact, runs that differ by round-off part (a
        // change of DFSPH's diagonal by rounding alone moved its shares
        // from 16.1 / 16.5 / 28.9 / 15.1 % to 10.7 / 6.9 / 18.7 / 13.6 %,
        // the first peaks the same to three digits; docs/validation.md).
        // The guard sits below that scatter (it catches a pressure gone
        // wrong, at about 0 %); the peaks and the front are the tight
        // checks.
        assert!(
            s.in_band >= MIN_IN_BAND,
            "{label}: sensor {}: {:.1} % in the band",
            k + 1,
            100.0 * s.in_band
        );
        assert!(
            s.peak.is_finite() && s.peak < 4.0 * s.band_peak.1,
            "{label}: sensor {}: first peak {:.3}, band to {:.3}",
            k + 1,
            s.peak,
            s.band_peak.1
        );
    }
}

#[test]
fn wcsph_against_the_experiments() {
    let c = measure(&builtin("dam-break-lobovsky"), "dam-break-lobovsky (H/40)");
    hold(&c, "wcsph");
}

#[test]
fn dfsph_against_the_experiments() {
    let c = measure(
        &builtin("dam-break-lobovsky-dfsph"),
        "dam-break-lobovsky-dfsph (H/40)",
    );
    hold(&c, "dfsph");
}

#[test]
#[ignore = "minutes: both schemes at H/40 and H/80 and WCSPH at H/160, against the issue's targets (docs/validation.md)"]
fn resolution_study_meets_the_targets() {
    let mut unmet = Vec::new();
    // WCSPH also at H/160 (51,200 particles, about 7 minutes here).
    for (name, resolutions) in [
        ("dam-break-lobovsky", &[40u64, 80, 160][..]),
        ("dam-break-lobovsky-dfsph", &[40, 80][..]),
    ] {
        for &across in resolutions {
            let scene = sph::scenes::resized(&builtin(name), 2 * across * across);
            let label = format!("{name} (H/{across})");
            let c = measure(&scene, &label);
            if c.front_error > 0.05 {
                unmet.push(format!("{label}: front {:.2} %", 100.0 * c.front_error));
            }
            for (k, s) in c.sensors.iter().enumerate() {
                if s.in_band < 0.7 || !s.peak_in_band() {
                    unmet.push(format!(
                        "{label}: sensor {}: {:.1} % in the band, first peak {:.3} (band {:.3}-{:.3})",
                        k + 1,
                        100.0 * s.in_band,
                        s.peak,
                        s.band_peak.0,
                        s.band_peak.1
                    ));
                }
            }
        }
    }
    assert!(unmet.is_empty(), "targets not met:\n{}", unmet.join("\n"));
}
