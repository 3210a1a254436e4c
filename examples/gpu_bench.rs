//! GPU throughput: dam-break-2d and dam-break-3d resized to each particle
//! count, f32, both neighbour modes (lists and on the fly), and DFSPH's
//! dam-break-2d-dfsph and bowl-3d-dfsph (lists), a warm-up batch then 32
//! timed steps in batches; prints the adapter, particle-steps per second,
//! milliseconds per step, simulated seconds per wall second and DFSPH's
//! solve iterations per step. `scripts/gpu-bench.sh` runs it on a real
//! GPU.
//!
//! ```text
//! cargo run --release --example gpu_bench -- [PARTICLES ...]   (default 1e5 1e6 4e6)
//! ```
#![allow(clippy::print_stdout)] // a benchmark reports

use sph::core::Solver;
use sph::core::scene::Scene;
use sph::gpu::{GpuContext, GpuSolver, NeighbourMode};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

fn bench<const D: usize>(
    ctx: &Arc<GpuContext>,
    name: &str,
    particles: u64,
    mode: NeighbourMode,
) -> Result<(), String> {
    let base = Scene::from_toml_str(sph::scenes::builtin(name).unwrap_or_default())
        .map_err(|e| e.to_string())?;
    let scene = sph::scenes::resized(&base, particles);
    let mut s = GpuSolver::<D>::with_mode(&scene, ctx.clone(), mode).map_err(|e| e.to_string())?;
    s.steps(8, None).map_err(|e| e.to_string())?;
    let steps: u32 = 32;
    let t0 = Instant::now();
    let simulated = s.time();
    let iterations = s.stats().solve_iterations;
    s.steps(u64::from(steps), None).map_err(|e| e.to_string())?;
    let wall = t0.elapsed().as_secs_f64();
    let simulated = s.time() - simulated;
    let n = s.len() as f64;
    let stats = s.stats();
    let iterations = (stats.solve_iterations - iterations) as f64 / f64::from(steps);
    println!(
        "{name:20} {:>9} particles  {:10} {:>6.1} neighbours  {:>9.3} ms/step  {:.3e} particle-steps/s  {:.3e} simulated s per s  {:>5.1} solve iterations/step",
        s.len(),
        format!("{:?}", s.neighbour_mode()),
        stats.neighbours.mean,
        1e3 * wall / f64::from(steps),
        n * f64::from(steps) / wall,
        simulated / wall,
        iterations,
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
        for mode in [NeighbourMode::Lists, NeighbourMode::OnTheFly] {
            for result in [
                bench::<2>(&ctx, "dam-break-2d", n, mode),
                bench::<3>(&ctx, "dam-break-3d", n, mode),
            ] {
                if let Err(e) = result {
                    eprintln!("error at {n} particles ({mode:?}): {e}");
                    return ExitCode::from(1);
                }
            }
        }
        // DFSPH (issue 16): its steps are longer, so the simulated time
        // per wall second is its figure against WCSPH's.
        for result in [
            bench::<2>(&ctx, "dam-break-2d-dfsph", n, NeighbourMode::Lists),
            bench::<3>(&ctx, "bowl-3d-dfsph", n, NeighbourMode::Lists),
        ] {
            if let Err(e) = result {
                eprintln!("error at {n} particles (DFSPH): {e}");
                return ExitCode::from(1);
            }
        }
    }
    ExitCode::SUCCESS
}
