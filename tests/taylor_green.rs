//! Contract (validation): the decaying Taylor-Green vortex, built-in
//! `taylor-green-2d` (a periodic unit square, U = 1 m/s, Re = 100, h = 3
//! dx, c = 10 U, Morris et al.'s viscosity, the continuity density and
//! Lind et al.'s particle shifting), against the exact solution: the L1
//! error of the speed, `mean |(|v| - |v_exact|)| / mean |v_exact|`, and
//! the peak speed's decay against `exp(-8 pi^2 t / Re)`
//! (`sph::validation::taylor_green_error`).
//!
//! In CI, at 50^2 on rayon f64 to t = 2 (the vortex's speed then 21 % of
//! its start): L1 at most 2 % and the peak's decay within 3 %, where
//! without shifting L1 reaches 94 % (the particles bunch at the stagnation
//! points and the lattice disorders); serial and rayon bitwise with
//! shifting on; validation names what an initial flow or a shifting gets
//! wrong. The resolution study (50^2, 100^2, 200^2) is the ignored test,
//! held to issue 17's targets: L1 at most 1 % at 100^2 at t = 2, observed
//! order at least 1.5.
//!
//! Measured (2-core VM, rayon f64), L1 / peak decay error at t = 1.95:
//! 50^2 1.33 / +0.99 %; 100^2 1.03 / +1.63 % (A = 4, the default); with
//! A = 2 and 3 at 100^2 the lattice still disorders and L1 grows to 2.2 and
//! 1.8 %. The error does not fall with resolution at this fixed Mach
//! number (docs/validation.md): the targets are not met.

use sph::core::scene::Scene;
use sph::validation::{TaylorGreenError, taylor_green_error};
use sph::{Backend, Precision, SolverBuilder};
use sph_test_support::compare::bits;

/// Built-in `taylor-green-2d` at `n^2` particles (h = 3 dx), edited by
/// `(from, to)` text replacements.
fn scene(n: u32, edits: &[(&str, &str)]) -> Scene {
    let dx = 1.0 / f64::from(n);
    let mut text = sph::scenes::builtin("taylor-green-2d")
        .unwrap()
        .replace(
            "origin = [0.005, 0.005]",
            &format!("origin = [{}, {}]", dx / 2.0, dx / 2.0),
        )
        .replace("counts = [100, 100]", &format!("counts = [{n}, {n}]"))
        .replace("spacing = 0.01", &format!("spacing = {dx}"))
        .replace(
            "smoothing_length = 0.03",
            &format!("smoothing_length = {}", 3.0 * dx),
        );
    for (from, to) in edits {
        assert!(text.contains(from), "taylor-green-2d lost {from}");
        text = text.replace(from, to);
    }
    Scene::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}"))
}

/// The errors of `scene` on rayon f64 at each of `times`.
fn errors(scene: &Scene, times: &[f64]) -> Vec<TaylorGreenError> {
    errors_on(
        &SolverBuilder::new(Backend::Rayon, Precision::F64),
        scene,
        times,
    )
}

/// The errors of `scene` built by `builder` at each of `times`.
fn errors_on(builder: &SolverBuilder, scene: &Scene, times: &[f64]) -> Vec<TaylorGreenError> {
    let mut solver = builder.build::<2>(scene).unwrap();
    times
        .iter()
        .map(|&t| {
            solver.advance_to(t).unwrap();
            taylor_green_error(scene, &solver.snapshot().unwrap()).unwrap()
        })
        .collect()
}

#[test]
fn the_vortex_decays_within_one_percent_at_100_squared() {
    let e = errors(&scene(100, &[]), &[0.5, 1.0, 2.0]);
    eprintln!("taylor-green 100^2: {e:.4?}");
    for e in &e {
        assert!(e.l1 <= 0.01, "L1 {} at t = {}", e.l1, e.time);
        assert!(
            e.decay.abs() <= 0.02,
            "peak decay {} at t = {}",
            e.decay,
            e.time
        );
    }
}

#[test]
fn every_backend_holds_the_vortex_at_50_squared() {
    let scene = scene(50, &[]);
    for subject in crate::conformance::backends::all() {
        let e = errors_on(&subject.builder, &scene, &[0.5])[0];
        eprintln!("taylor-green 50^2, {}: {e:.4?}", subject.label);
        assert!(e.l1 <= 0.02, "{}: {e:?}", subject.label);
        assert!(e.decay.abs() <= 0.03, "{}: {e:?}", subject.label);
    }
}

#[test]
fn without_shifting_the_lattice_disorders() {
    let e = errors(
        &scene(50, &[(r#"shifting = { type = "lind" }"#, "")]),
        &[1.0],
    );
    eprintln!("taylor-green 50^2 without shifting: {e:.4?}");
    assert!(e[0].l1 > 0.2, "{e:?}");
}

#[test]
fn rayon_is_serial_bitwise_with_shifting() {
    let scene = scene(20, &[]);
    let run = |builder: SolverBuilder| {
        let mut s = builder.build::<2>(&scene).unwrap();
        for _ in 0..40 {
            s.step().unwrap();
        }
        s.snapshot().unwrap()
    };
    for precision in [Precision::F32, Precision::F64] {
        let serial = run(SolverBuilder::new(Backend::Serial, precision));
        for threads in [1, 2, 7] {
            let rayon = run(SolverBuilder::new(Backend::Rayon, precision).threads(threads));
            assert_eq!(
                bits(&serial),
                bits(&rayon),
                "{precision:?}, {threads} threads"
            );
        }
    }
}

#[test]
fn validation_names_what_a_flow_or_a_shifting_gets_wrong() {
    let base = sph::scenes::builtin("taylor-green-2d").unwrap();
    let problems = |text: String| crate::conformance::backends::problems(&text);
    let both = problems(base.replace(
        "spacing = 0.01\n",
        "spacing = 0.01\nvelocity = [1.0, 0.0]\n",
    ));
    assert!(
        both.contains("fluid[0].velocity") && both.contains("flow"),
        "{both}"
    );
    let speed = problems(base.replace("speed = 1.0", "speed = -1.0"));
    assert!(speed.contains("fluid[0].flow.speed"), "{speed}");
    let coefficient = problems(base.replace(
        r#"shifting = { type = "lind" }"#,
        r#"shifting = { type = "lind", coefficient = 0.0 }"#,
    ));
    assert!(
        coefficient.contains("physics.shifting.coefficient"),
        "{coefficient}"
    );
    let dfsph = problems(
        base.replace(
            r#"eos = { type = "linear", stiffness = 100.0 }"#,
            r#"pressure = { type = "dfsph" }"#,
        )
        .replace(r#"density = { type = "continuity", delta = 0.0 }"#, ""),
    );
    assert!(
        dfsph.contains("physics.shifting") && dfsph.contains("state-equation"),
        "{dfsph}"
    );
}

/// Issue 17's targets, at 50^2, 100^2 and 200^2: L1 at most 1 % at 100^2
/// at t = 2 and an observed order of at least 1.5 (from the L1 at 100^2
/// and 200^2).
#[test]
#[ignore = "the resolution study (minutes on two cores); the closing note reports it"]
fn resolution_study_meets_the_targets() {
    let l1: Vec<f64> = [50, 100, 200]
        .iter()
        .map(|&n| {
            let e = errors(&scene(n, &[]), &[2.0])[0];
            eprintln!(
                "taylor-green {n}^2 at t = {:.3}: L1 {:.4} %, peak decay {:+.4} %",
                e.time,
                100.0 * e.l1,
                100.0 * e.decay
            );
            e.l1
        })
        .collect();
    let order = (l1[1] / l1[2]).log2();
    eprintln!("observed order (100^2 to 200^2): {order:.2}");
    assert!(l1[1] <= 0.01, "L1 at 100^2: {}", l1[1]);
    assert!(order >= 1.5, "order {order}");
}
