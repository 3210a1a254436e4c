//! Contract: without walls and gravity, the pressure and viscosity forces
//! are pairwise antisymmetric, so total momentum stays at its initial value
//! to round-off, on every backend: over 1000 steps of a block with random
//! velocities the drift relative to the total absolute momentum `sum m |v|`
//! stays below 1e-12 times the precision's unit round-off in units of
//! f64's (1e-12 in f64, 5.4e-4 in f32).
//!
//! The seed form `-(1/rho_i) sum (p_i + p_j)/2 m_j/rho_j grad W` is
//! antisymmetric too once multiplied by m_i (its pair weight `m_i m_j (p_i +
//! p_j) / (2 rho_i rho_j)` is symmetric), so it also conserves momentum.
//! Measured (deterministic in f64; the same figures before the scheme
//! layer, to every digit): serial f64 symmetric 2.3e-16, seed 2.0e-16,
//! continuity density 8.0e-17; rayon f32 6.0e-8, 8.5e-8, 4.1e-8; GPU f32
//! (lavapipe) 5.8e-8, 8.4e-8, 4.1e-8.

use super::backends::{self, Subject};
use sph::core::geometry::SdfSpec;
use sph::core::scene::{
    BoundaryModel, DensitySpec, FluidBlock, PressureForm, Scene, ViscositySpec,
};

/// A 12 x 12 block, each particle its own one-particle block so that it
/// gets its own pseudo-random velocity (the lattice, ids and masses of one
/// 12 x 12 block).
fn free_block(form: PressureForm, density: DensitySpec, viscosity: ViscositySpec) -> Scene {
    let mut s =
        Scene::from_toml_str(include_str!("../../sph-core/tests/data/minimal_2d.toml")).unwrap();
    let spacing = 0.02;
    s.fluid = (0..144u32)
        .map(|id| {
            let k = f64::from(id);
            FluidBlock {
                origin: vec![
                    0.3 + spacing * f64::from(id % 12),
                    0.3 + spacing * f64::from(id / 12),
                ],
                counts: vec![1, 1],
                spacing,
                mass: None,
                density: None,
                volume: Default::default(),
                velocity: Some(vec![(k * 12.9898).sin() * 0.5, (k * 78.233).cos() * 0.5]),
                flow: None,
            }
        })
        .collect();
    s.physics.smoothing_length = 0.05;
    s.physics.gravity = vec![0.0, 0.0];
    s.physics.pressure_form = Some(form);
    s.physics.density = density;
    s.physics.viscosity = viscosity;
    // The geometry only bounds statistics; with model none there are no
    // wall forces at all.
    s.boundary.geometry = SdfSpec::InsideBox {
        center: vec![0.5, 0.5],
        half_extents: vec![10.0, 10.0],
    };
    s.boundary.model = BoundaryModel::None;
    s.boundary.guard = None;
    s
}

/// Relative momentum drift `max_t |P(t) - P(0)| / max_t sum m |v|`.
fn drift(
    subject: &Subject,
    form: PressureForm,
    density: DensitySpec,
    viscosity: ViscositySpec,
) -> f64 {
    let scene = free_block(form, density, viscosity);
    let masses: Vec<f64> = scene.particles::<f64, 2>().masses;
    let mut solver = subject.builder.build::<2>(&scene).unwrap();
    let p0 = solver.snapshot().unwrap().momentum(&masses);
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for _ in 0..1000 {
        solver.step().unwrap();
        let s = solver.snapshot().unwrap();
        let abs: f64 = s
            .velocities
            .iter()
            .zip(&masses)
            .map(|(v, m)| v.norm() * m)
            .sum();
        scale = scale.max(abs);
        worst = worst.max((s.momentum(&masses) - p0).norm());
    }
    assert!(scale > 0.0);
    let d = worst / scale;
    eprintln!(
        "{}: {form:?}, {density:?}, {viscosity:?}: relative drift {d:e}",
        subject.label
    );
    d
}

/// Mueller et al.'s viscosity, as every case but Morris's has.
const MUELLER: ViscositySpec = ViscositySpec::Mueller { mu: 0.5 };

fn conserves(form: PressureForm, density: DensitySpec, viscosity: ViscositySpec) {
    for subject in backends::all() {
        let d = drift(&subject, form, density, viscosity);
        let bound = 1e-12 * subject.epsilon_ratio();
        assert!(
            d < bound,
            "{}: {form:?}, {density:?}, {viscosity:?}: relative momentum drift {d:e} (bound {bound:e})",
            subject.label
        );
    }
}

#[test]
fn symmetric_form_conserves_momentum_to_round_off() {
    conserves(PressureForm::Symmetric, DensitySpec::Summation, MUELLER);
}

#[test]
fn seed_form_conserves_momentum_to_round_off() {
    conserves(PressureForm::Seed, DensitySpec::Summation, MUELLER);
}

#[test]
fn continuity_density_conserves_momentum_to_round_off() {
    // The density model changes the pressures, not the forces' symmetry;
    // the diffusion acts on density only.
    conserves(
        PressureForm::Symmetric,
        DensitySpec::Continuity {
            delta: 0.1,
            dissipative: false,
        },
        MUELLER,
    );
}

#[test]
fn morris_viscosity_conserves_momentum_to_round_off() {
    // Morris et al.'s pair weight m_i m_j (rho_i + rho_j) / (rho_i rho_j)
    // times (v_i - v_j) is antisymmetric: the laminar viscosity conserves
    // momentum as Mueller's does (the same kinematic viscosity, mu / rho0).
    conserves(
        PressureForm::Symmetric,
        DensitySpec::Summation,
        ViscositySpec::Morris { nu: 5e-4 },
    );
}
