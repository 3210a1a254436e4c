//! GPU throughput: dam-break-2d and dam-break-3d resized to each particle
//! count, f32, a few warm-up steps then timed steps; prints the adapter,
//! particle-steps per second and milliseconds per step. `scripts/gpu-bench.sh`
//! runs it on a real GPU.
//!
//! ```text
//! cargo run --release --example gpu_bench -- [PARTICLES ...]   (default 1e5 1e6 4e6)
//! ```
#![allow(clippy::print_stdout)] // a benchmark reports

use sph::core::Solver;
use sph::core::scene::Scene;
use sph::gpu::{GpuContext, GpuSolver};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

fn bench<const D: usize>(ctx: &Arc<GpuContext>, name: &str, particles: u64) -> Result<(), String> {
    let base = Scene::from_toml_str(sph::scenes::builtin(name).unwrap_or_default())
        .map_err(|e| e.to_string())?;
    let scene = sph::scenes::resized(&base, particles);
    let mut s = GpuSolver::<D>::new(&scene, ctx.clone()).map_err(|e| e.to_string())?;
    for _ in 0..3 {
        s.step().map_err(|e| e.to_string())?;
    }
    let steps = 20;
    let t0 = Instant::now();
    for _ in 0..steps {
        s.step().map_err(|e| e.to_string())?;
    }
    let wall = t0.elapsed().as_secs_f64();
    let n = s.len() as f64;
    let nb = s.stats().neighbours.mean;
    println!(
        "{name:14} {:>9} particles  {:>6.1} neighbours  {:>9.3} ms/step  {:.3e} particle-steps/s",
        s.len(),
        nb,
        1e3 * wall / f64::from(steps),
        n * f64::from(steps) / wall
    );
    Ok(())
}

fn main() -> ExitCode {
    let sizes: Vec<u64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse::<f64>().ok())
        .map(|x| x as u64)
        .collect();
    let sizes = if sizes.is_empty() {
        vec![100_000, 1_000_000, 4_000_000]
    } else {
        sizes
    };
    let ctx = match GpuContext::new() {
        Ok(c) => Arc::new(c),
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    println!("GPU: {}", ctx.describe());
    for &n in &sizes {
        for result in [
            bench::<2>(&ctx, "dam-break-2d", n),
            bench::<3>(&ctx, "dam-break-3d", n),
        ] {
            if let Err(e) = result {
                eprintln!("error at {n} particles: {e}");
                return ExitCode::from(1);
            }
        }
    }
    ExitCode::SUCCESS
}
