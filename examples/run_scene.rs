//! Runs a built-in scene (or a TOML file) for a number of steps and prints
//! statistics every so often; a stand-in for `sph run` until the command
//! line lands.
//!
//! ```text
//! cargo run --release --example run_scene -- seed-1 2000 [serial|rayon] [f32|f64] [particles]
//! ```
#![allow(clippy::print_stdout)] // an example's job is to print

use sph::core::scene::Scene;
use sph::core::{Solver, SolverError};
use sph::{AnySolver, Backend, Precision, SolverBuilder};
use std::process::ExitCode;

fn run<const D: usize>(solver: &mut dyn Solver<D>, steps: u64) -> Result<(), SolverError> {
    let t0 = std::time::Instant::now();
    for k in 1..=steps {
        let s = solver.step()?;
        if k % (steps / 10).max(1) == 0 || k == steps {
            let st = solver.stats();
            println!(
                "step {:6} t {:8.3} dt {:.2e} nbrs {:2}/{:5.1}/{:3} vmax {:8.4} rho err max {:.3} mean {:.3} outside {} guard {}",
                s.step,
                s.time,
                s.dt,
                s.neighbours.min,
                s.neighbours.mean,
                s.neighbours.max,
                s.max_speed,
                s.max_density_error,
                s.mean_density_error,
                st.particles_outside,
                st.guard_activations
            );
        }
    }
    let snap = solver.snapshot()?;
    let (lo, hi) = snap
        .densities
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &d| (a.min(d), b.max(d)));
    let wall = t0.elapsed().as_secs_f64();
    let speed = |k: usize| snap.velocities[k].norm();
    if let Some(k) = (0..snap.len()).max_by(|&a, &b| speed(a).total_cmp(&speed(b))) {
        println!(
            "fastest: particle {k} at {:?}, speed {:.4}, density {:.4}",
            snap.positions[k].as_slice(),
            speed(k),
            snap.densities[k]
        );
    }
    let dense = |k: usize| snap.densities[k];
    if let Some(k) = (0..snap.len()).max_by(|&a, &b| dense(a).total_cmp(&dense(b))) {
        println!(
            "densest: particle {k} at {:?}, density {:.4}",
            snap.positions[k].as_slice(),
            dense(k)
        );
    }
    println!(
        "density range [{lo:.4}, {hi:.4}]; {:.3} s wall, {:.3e} particle-steps/s",
        wall,
        (solver.len() as f64 * steps as f64) / wall
    );
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("seed-1", String::as_str);
    let steps: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let backend: Backend = args
        .get(3)
        .and_then(|s| s.parse().ok())
        .unwrap_or(Backend::Rayon);
    let precision: Precision = args
        .get(4)
        .and_then(|s| s.parse().ok())
        .unwrap_or(Precision::F64);
    let text = sph::scenes::builtin(name)
        .map(str::to_owned)
        .or_else(|| std::fs::read_to_string(name).ok());
    let Some(text) = text else {
        eprintln!(
            "error: `{name}` is neither a built-in scene ({}) nor a readable file",
            sph::scenes::names().collect::<Vec<_>>().join(", ")
        );
        return ExitCode::from(2);
    };
    let scene = match Scene::from_toml_str(&text) {
        Ok(s) => match args.get(5).and_then(|s| s.parse::<u64>().ok()) {
            Some(n) => sph::scenes::resized(&s, n),
            None => s,
        },
        Err(e) => {
            eprintln!("error: {name}: {e}");
            return ExitCode::from(2);
        }
    };
    let result = match SolverBuilder::new(backend, precision).build_any(&scene) {
        Ok(AnySolver::D2(mut s)) => run(s.as_mut(), steps),
        Ok(AnySolver::D3(mut s)) => run(s.as_mut(), steps),
        Err(e) => Err(e),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
