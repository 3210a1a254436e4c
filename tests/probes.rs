//! Contract (probes, `sph_core::probes`): every backend's probe readings
//! are the sums over its own particles that the probes' definition states,
//! computed here directly in f64 from the backend's snapshot (every
//! particle tested, no grid): serial f64 to 1e-9 of the pressure scale,
//! the GPU (f32) to 2e-4 of it; rayon bitwise serial; across a periodic
//! face too. Sampling leaves the run as it was: a run that samples after
//! every step is bitwise the run that does not (on the GPU: within its
//! run-to-run variation). In the settled tank, the sensors read the
//! hydrostatic pressure and the gauges the depth
//! (tests/hydrostatic_tank.rs).

#![allow(clippy::unwrap_used, clippy::print_stderr)] // a test reports

use nalgebra::SVector;
use sph::core::kernels::{AnyKernel, Kernel};
use sph::core::model::Model;
use sph::core::probes::{PointSums, ProbeReading};
use sph::core::scene::{ProbeSpec, Scene};
use sph::core::{Snapshot, Solver};
use sph::{Backend, Precision, SolverBuilder};

fn builtin(name: &str) -> Scene {
    Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap()
}

fn pressure(name: &str, at: &[f64]) -> ProbeSpec {
    ProbeSpec::Pressure {
        name: name.into(),
        position: at.to_vec(),
    }
}

fn height(name: &str, at: &[f64], length: f64) -> ProbeSpec {
    ProbeSpec::Height {
        name: name.into(),
        position: at.to_vec(),
        length,
    }
}

/// The dam break mid-collapse, with sensors on the walls, in the water and
/// in the air, and gauges in the column and at the front.
fn dam_break() -> Scene {
    let mut s = builtin("dam-break-2d");
    s.probes = vec![
        pressure("floor", &[0.05, 0.0]),
        pressure("back", &[0.0, 0.05]),
        pressure("corner", &[0.0, 0.0]),
        pressure("water", &[0.05, 0.1]),
        pressure("air", &[0.6, 0.3]),
        height("column", &[0.02, 0.0], 0.4),
        height("front", &[0.15, 0.0], 0.4),
    ];
    s
}

/// The readings the probes' definition gives for `snap`: every particle
/// within the support of every point, in f64.
fn reference<const D: usize>(scene: &Scene, snap: &Snapshot<D>) -> Vec<ProbeReading> {
    let model = Model::<f64, D>::new(scene).unwrap();
    let masses = scene.particles::<f64, D>().masses;
    let kernel = AnyKernel::<f64, D>::new(scene.physics.kernels.density, model.h).unwrap();
    let g = model.gravity.unwrap_or_else(SVector::zeros);
    let sums: Vec<PointSums> = model
        .probes
        .points()
        .iter()
        .map(|x| {
            let mut s = PointSums::default();
            let particles = snap.positions.iter().zip(&masses);
            for ((xj, m), (rho, p)) in particles.zip(snap.densities.iter().zip(&snap.pressures)) {
                let r = model.domain.displacement(x, xj);
                if r.norm_squared() >= model.h * model.h {
                    continue;
                }
                let vw = m / rho * kernel.w(r.norm());
                s.volume += vw;
                s.pressure += vw * (p + rho * g.dot(&r));
            }
            s
        })
        .collect();
    model.probes.readings(&sums)
}

/// Asserts `got` within `tol` of `want`: pressures relative to `scale`
/// Pa, fractions absolutely, heights relative to the support.
fn agree(got: &[ProbeReading], want: &[ProbeReading], scale: f64, h: f64, tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: one reading per probe");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        match (g, w) {
            (
                ProbeReading::Pressure {
                    pressure: p,
                    fraction: f,
                },
                ProbeReading::Pressure {
                    pressure: pw,
                    fraction: fw,
                },
            ) => {
                assert!(
                    (p - pw).abs() <= tol * scale && (f - fw).abs() <= tol,
                    "{what}: probe {k}: pressure {p} (want {pw}), fraction {f} (want {fw})"
                );
            }
            (ProbeReading::Height { height: a }, ProbeReading::Height { height: b }) => {
                assert!(
                    (a - b).abs() <= tol * h,
                    "{what}: probe {k}: height {a} (want {b})"
                );
            }
            _ => panic!("{what}: probe {k}: {g:?} is not of the kind of {w:?}"),
        }
    }
}

fn run<const D: usize>(scene: &Scene, builder: &SolverBuilder, t: f64) -> Box<dyn Solver<D>> {
    let mut solver = builder.build::<D>(scene).unwrap();
    solver.advance_to(t).unwrap();
    solver
}

/// rho0 g times the column's height: the dam break's pressure scale.
const DAM_SCALE: f64 = 1000.0 * 9.81 * 0.2;

#[test]
fn cpu_probes_are_the_sums_over_the_particles() {
    let scene = dam_break();
    let mut serial = run::<2>(
        &scene,
        &SolverBuilder::new(Backend::Serial, Precision::F64),
        0.05,
    );
    let got = serial.probe().unwrap();
    let want = reference(&scene, &serial.snapshot().unwrap());
    eprintln!("serial f64 at t = 0.05: {got:?}");
    agree(
        &got,
        &want,
        DAM_SCALE,
        scene.physics.smoothing_length,
        1e-9,
        "serial f64",
    );
    // The probes see what they should: water on the floor, half a support
    // of it on a wall, a quarter in the corner, none in the air.
    let fraction = |k: usize| match got[k] {
        ProbeReading::Pressure { fraction, .. } => fraction,
        ProbeReading::Height { .. } => unreachable!(),
    };
    assert!(
        (fraction(3) - 1.0).abs() < 0.05,
        "in the water: {}",
        fraction(3)
    );
    assert!(
        (fraction(0) - 0.5).abs() < 0.1,
        "on the floor: {}",
        fraction(0)
    );
    assert!(
        (fraction(2) - 0.25).abs() < 0.1,
        "in the corner: {}",
        fraction(2)
    );
    assert_eq!(
        got[4],
        ProbeReading::Pressure {
            pressure: 0.0,
            fraction: 0.0
        }
    );
    for threads in [1, 3] {
        let mut rayon = run::<2>(
            &scene,
            &SolverBuilder::new(Backend::Rayon, Precision::F64).threads(threads),
            0.05,
        );
        assert_eq!(rayon.probe().unwrap(), got, "rayon on {threads} threads");
    }
    let mut f32_serial = run::<2>(
        &scene,
        &SolverBuilder::new(Backend::Serial, Precision::F32),
        0.05,
    );
    let got = f32_serial.probe().unwrap();
    let want = reference(&scene, &f32_serial.snapshot().unwrap());
    agree(
        &got,
        &want,
        DAM_SCALE,
        scene.physics.smoothing_length,
        2e-5,
        "serial f32",
    );
}

#[test]
fn probes_reach_across_a_periodic_face() {
    let mut scene = sph::scenes::resized(&builtin("taylor-green-2d"), 900);
    // Where the vortex's pressure peaks, on the faces and in a corner.
    scene.probes = vec![
        pressure("face", &[0.0, 0.5]),
        pressure("corner", &[0.0, 0.0]),
        pressure("inside", &[0.25, 0.25]),
    ];
    let mut solver = run::<2>(
        &scene,
        &SolverBuilder::new(Backend::Serial, Precision::F64),
        0.02,
    );
    let got = solver.probe().unwrap();
    let want = reference(&scene, &solver.snapshot().unwrap());
    agree(
        &got,
        &want,
        1.0,
        scene.physics.smoothing_length,
        1e-9,
        "periodic",
    );
    for r in &got {
        let ProbeReading::Pressure { fraction, .. } = r else {
            unreachable!()
        };
        assert!(
            (fraction - 1.0).abs() < 0.05,
            "a face is inside the fluid: {got:?}"
        );
    }
}

#[test]
fn sampling_leaves_the_run_as_it_was() {
    let scene = dam_break();
    let builder = SolverBuilder::new(Backend::Rayon, Precision::F64);
    let mut sampled = builder.build::<2>(&scene).unwrap();
    for _ in 0..40 {
        sampled.step().unwrap();
        sampled.probe().unwrap();
    }
    let mut plain = builder.build::<2>(&scene).unwrap();
    plain.steps(40, None).unwrap();
    assert_eq!(sampled.snapshot().unwrap(), plain.snapshot().unwrap());
}

#[test]
fn gpu_probes_are_the_sums_over_its_particles() {
    let Some(gpu) = crate::conformance::backends::gpu_subject() else {
        return;
    };
    let scene = dam_break();
    let builder = gpu.builder;
    let mut gpu = run::<2>(&scene, &builder, 0.05);
    let state = gpu.save_state().unwrap();
    let got = gpu.probe().unwrap();
    let snap = gpu.snapshot().unwrap();
    let want = reference(&scene, &snap);
    eprintln!("gpu at t = 0.05: {got:?}");
    agree(
        &got,
        &want,
        DAM_SCALE,
        scene.physics.smoothing_length,
        2e-4,
        "gpu",
    );
    // Sampling reads the state and leaves it as it was; the steps after it
    // are those of a solver that did not sample (restored from the state
    // before the sample), to within the device's run-to-run variation (its
    // scatter's atomics order neighbours differently from run to run).
    assert_eq!(gpu.snapshot().unwrap(), snap, "sampling changed the state");
    gpu.steps(20, None).unwrap();
    let mut plain = builder.build::<2>(&scene).unwrap();
    plain.restore_state(&state).unwrap();
    plain.steps(20, None).unwrap();
    let (a, b) = (gpu.snapshot().unwrap(), plain.snapshot().unwrap());
    assert_eq!(a.step, b.step);
    let apart = a
        .positions
        .iter()
        .zip(&b.positions)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    eprintln!("gpu: sampled and plain runs {apart:.3e} m apart after 20 more steps");
    assert!(
        apart < 1e-4 * scene.physics.smoothing_length,
        "sampled and plain runs {apart:e} m apart"
    );
}

#[test]
fn validation_names_each_bad_probe() {
    let base = include_str!("../sph-core/tests/data/minimal_2d.toml");
    let problems =
        |extra: &str| crate::conformance::backends::problems(&format!("{base}\n{extra}"));
    let good = "[[probe]]\nname = \"P1\"\nkind = \"pressure\"\nposition = [1.0, 0.0]\n\
                [[probe]]\nname = \"H.1\"\nkind = \"height\"\nposition = [1.0, 0.0]\nlength = 1.0\n";
    assert_eq!(problems(good), "");
    let all = problems(
        "[output]\nevery = 10\nprobe_interval = -1.0\n\
         [[probe]]\nname = \"P 1\"\nkind = \"pressure\"\nposition = [1.0, 0.0, 0.0]\n\
         [[probe]]\nname = \"H\"\nkind = \"height\"\nposition = [1.0, 0.0]\nlength = 0.0\n\
         [[probe]]\nname = \"H\"\nkind = \"height\"\nposition = [1.0, 0.0]\nlength = 1e3\n",
    );
    for want in [
        "output.probe_interval: must be finite and > 0, got -1",
        "probe[0].name: must be 1 to 64 letters, digits",
        "probe[0].position: must have 2 entries",
        "probe[1].length: must be finite and > 0, got 0",
        "probe[2].name: \"H\" already names probe[1]",
        "probe[2].length: a gauge samples a point every 0.125 supports, at most 4096 points",
    ] {
        assert!(all.contains(want), "missing {want:?} in:\n{all}");
    }
    let weightless = problems(good).is_empty() && {
        let text =
            format!("{base}\n{good}").replace("gravity = [0.0, -9.81]", "gravity = [0.0, 0.0]");
        crate::conformance::backends::problems(&text).contains(
            "probe[1]: a height gauge points up, against gravity, and physics.gravity is zero",
        )
    };
    assert!(weightless, "a gauge without gravity is refused");
    let unsampled = problems("[output]\nevery = 10\nprobe_interval = 0.01\n");
    assert!(
        unsampled.contains("output.probe_interval: the scene has no [[probe]] to sample"),
        "{unsampled}"
    );
    let unknown = problems("[[probe]]\nname = \"P\"\nkind = \"velocity\"\nposition = [1.0, 0.0]\n");
    assert!(
        unknown.contains("velocity"),
        "an unknown kind is named: {unknown}"
    );
    let periodic = crate::conformance::backends::problems(
        &sph::scenes::builtin("taylor-green-2d").unwrap().replace(
            "[physics]",
            "[[probe]]\nname = \"out\"\nkind = \"pressure\"\nposition = [1.0, 0.5]\n\n[physics]",
        ),
    );
    assert!(
        periodic.contains(
            "probe[0].position[0]: must lie inside the periodic domain [0, 1) on axis 0, got 1"
        ),
        "{periodic}"
    );
}
