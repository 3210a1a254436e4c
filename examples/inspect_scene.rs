//! Reads a scene file, validates it and prints what the model will use:
//! particle count and mass, the kernels with their normalisation checked by
//! quadrature, the equation of state at rest, and the wall's density profile
//! from the boundary model.
//!
//! ```text
//! cargo run --release --example inspect_scene -- sph-core/tests/data/minimal_2d.toml
//! ```
#![allow(clippy::print_stdout)] // an example's job is to print

use sph::boundaries::{WallModel, Walls};
use sph::core::constants::unit_sphere_measure;
use sph::core::eos::Eos;
use sph::core::kernels::{AnyKernel, Kernel, KernelKind};
use sph::core::scene::Scene;
use std::process::ExitCode;

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: inspect_scene SCENE.toml");
        return ExitCode::from(2);
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let scene = match Scene::from_toml_str(&text) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return ExitCode::from(2);
        }
    };
    match scene.dimension {
        2 => report::<2>(&scene),
        _ => report::<3>(&scene),
    }
    ExitCode::SUCCESS
}

/// `int W` over the support by the midpoint rule on 20000 shells.
fn normalisation<const D: usize>(k: &AnyKernel<f64, D>) -> f64 {
    let h = k.support();
    let n = 20_000;
    let dr = h / n as f64;
    (0..n)
        .map(|i| {
            let r = (i as f64 + 0.5) * dr;
            k.w(r) * r.powi(D as i32 - 1) * dr
        })
        .sum::<f64>()
        * unit_sphere_measure::<D>()
}

fn report<const D: usize>(scene: &Scene) {
    let ph = &scene.physics;
    let h = ph.smoothing_length;
    println!("scene `{}` ({}D): {}", scene.name, D, scene.description);
    println!("  particles: {}", scene.particle_count());
    for (b, block) in scene.fluid.iter().enumerate() {
        println!(
            "  fluid[{b}]: {} particles, spacing {}, mass {:.6}",
            block.particle_count(),
            block.spacing,
            block.particle_mass::<D>(ph)
        );
    }
    println!("  h = {h}, rest density = {}", ph.rest_density);
    let roles = [
        ("density", ph.kernels.density),
        ("pressure", ph.kernels.pressure),
        ("viscosity", ph.kernels.viscosity),
    ];
    for (role, kind) in roles {
        if let Ok(k) = AnyKernel::<f64, D>::new(kind, h) {
            println!(
                "  {role:9} kernel {kind:13} integral of W = {:.6}",
                normalisation(&k)
            );
        }
    }
    if let Some(Ok(eos)) = ph.eos.as_ref().map(|e| Eos::<f64>::new(e, ph.rest_density)) {
        println!(
            "  EOS {:?}: p(rho0) = {}, p(1.01 rho0) = {:.6}, sound speed {:.4}",
            ph.eos,
            eos.pressure(ph.rest_density),
            eos.pressure(1.01 * ph.rest_density),
            eos.sound_speed()
        );
    }
    match Walls::<f64, D>::from_scene(scene) {
        Ok(walls) => match &walls.model {
            WallModel::DensityMap(map) => {
                println!("  density-map wall: solid share of the kernel against distance phi/h");
                for s in [0.0, 0.1, 0.25, 0.5, 0.75, 1.0] {
                    println!("    phi/h = {s:4}: {:.6}", map.volume_fraction(s * h));
                }
            }
            WallModel::Penalty(p) => println!("  penalty wall, acting within {}", p.range()),
            WallModel::None => println!("  no wall forces"),
        },
        Err(e) => println!("  walls: {e}"),
    }
    // The seed's bug, for comparison: its 3D spiky constant in 2D.
    if D == 2 {
        let seed = |r: f64| 15.0 / (std::f64::consts::PI * h.powi(6)) * (h - r).powi(3);
        let n = 20_000;
        let dr = h / n as f64;
        let integral: f64 = (0..n)
            .map(|i| (i as f64 + 0.5) * dr)
            .map(|r| seed(r) * r * dr)
            .sum::<f64>()
            * unit_sphere_measure::<2>();
        let ours = AnyKernel::<f64, 2>::new(KernelKind::Spiky, h)
            .map(|k| normalisation(&k))
            .unwrap_or(f64::NAN);
        println!(
            "  spiky in 2D: the seed's 3D constant integrates to {integral:.4}; ours to {ours:.6}"
        );
    }
}
