//! Contract: `[domain]` periodic axes on every backend. A particle
//! leaving through a periodic face comes back through the opposite one,
//! pairs interact across the wrap by the minimum image, and so a
//! periodic box has no edge at all:
//! - the shear wave of `viscous_shear_wave`, in a box it fills with both
//!   axes periodic and riding on a stream of 0.5 m/s along x (every
//!   particle crosses the wrap once in the 0.3 s: its length is 0.15 m),
//!   decays at the exact rate over every particle: amplitude within 1 %
//!   of `exp(-nu k^2 t)`, WCSPH and DFSPH, serial f64, rayon f32 and the
//!   GPU's f32;
//! - total momentum across the wrap is conserved to round-off (relative
//!   to `sum m |v|`, 1e-12 times the precision's unit round-off in units
//!   of f64's), every particle stays inside the box, and rayon is bitwise
//!   serial with 1, 2 and 7 threads;
//! - validation rejects a periodic axis shorter than two supports, a
//!   particle outside the periodic extent and a flag missing, naming the
//!   field.
//!
//! Measured: amplitude over exact 1.0030 (WCSPH and DFSPH, serial f64),
//! 1.0038 (rayon f32 and the GPU on lavapipe); transverse speed at most
//! 1.4e-4 U; momentum drift over 60 steps of a stirred stream 4.9e-15
//! (serial f64), 3.0e-9 (rayon f32), 1.9e-9 (GPU).

use crate::conformance::backends;
use crate::viscous_shear_wave::{DX, N, WCSPH, decays_exactly, periodic_scene};
use sph::{Backend, Precision, SolverBuilder};
use sph_test_support::compare::bits;

/// The stream the wave rides on, m/s.
const STREAM: f64 = 0.5;

#[test]
fn the_shear_wave_decays_exactly_in_a_periodic_box() {
    decays_exactly(
        "periodic shear wave",
        &backends::all(),
        periodic_scene,
        true,
        STREAM,
    );
}

#[test]
fn momentum_is_conserved_across_the_wrap_and_rayon_is_serial() {
    let scene = periodic_scene(WCSPH);
    let masses = scene.particles::<f64, 2>().masses;
    let run = |builder: SolverBuilder| {
        let mut s = builder.build::<2>(&scene).unwrap();
        let mut state = s.save_state().unwrap();
        for (k, v) in state.velocities.iter_mut().enumerate() {
            // A stream and a pseudo-random stir, both crossing the wrap.
            let k = k as f64;
            *v = nalgebra::Vector2::new(
                STREAM + 0.05 * (k * 12.9898).sin(),
                0.05 * (k * 78.233).cos(),
            )
            .map(|c| f64::from(c as f32));
        }
        s.restore_state(&state).unwrap();
        let p0 = s.snapshot().unwrap().momentum(&masses);
        let mut worst: f64 = 0.0;
        for _ in 0..60 {
            s.step().unwrap();
            let snap = s.snapshot().unwrap();
            let scale: f64 = snap
                .velocities
                .iter()
                .zip(&masses)
                .map(|(v, m)| v.norm() * m)
                .sum();
            worst = worst.max((snap.momentum(&masses) - p0).norm() / scale);
        }
        (s.snapshot().unwrap(), worst)
    };
    let side = N as f64 * DX;
    for subject in backends::all() {
        let (end, drift) = run(subject.builder.clone());
        let bound = 1e-12 * subject.epsilon_ratio();
        eprintln!(
            "{}: periodic momentum drift over 60 steps: {drift:e}",
            subject.label
        );
        assert!(
            drift < bound,
            "{}: momentum drift {drift:e} (bound {bound:e})",
            subject.label
        );
        assert!(
            end.positions
                .iter()
                .all(|x| (0.0..side).contains(&x.x) && (0.0..side).contains(&x.y)),
            "{}: a particle outside the periodic box",
            subject.label
        );
    }
    let (serial, _) = run(SolverBuilder::new(Backend::Serial, Precision::F64));
    for threads in [1, 2, 7] {
        let (rayon, _) = run(SolverBuilder::new(Backend::Rayon, Precision::F64).threads(threads));
        assert!(
            bits(&rayon) == bits(&serial),
            "rayon({threads}) differs from serial"
        );
    }
}

#[test]
fn validation_names_what_a_periodic_scene_gets_wrong() {
    let mut short = periodic_scene(WCSPH);
    short.physics.smoothing_length = 0.1; // 2 h = 0.2 > the box's 0.15
    let text = short.validate().unwrap_err().to_string();
    assert!(
        text.contains("domain.periodic[0]") && text.contains("two supports"),
        "{text}"
    );
    let mut outside = periodic_scene(WCSPH);
    outside.fluid[0].origin[1] = -DX / 2.0;
    let text = outside.validate().unwrap_err().to_string();
    assert!(
        text.contains("fluid[0]") && text.contains("periodic extent"),
        "{text}"
    );
    let mut wrong = periodic_scene(WCSPH);
    wrong.domain.as_mut().unwrap().periodic.pop();
    let text = wrong.validate().unwrap_err().to_string();
    assert!(
        text.contains("domain.periodic") && text.contains("2 entries"),
        "{text}"
    );
}
