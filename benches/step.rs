//! Throughput of whole steps: serial and rayon, f32, on dam-break-2d at
//! 1e3, 1e4, 1e5 particles and bowl-3d at 1e4, 1e5. Reported as elements
//! (particles) per second, i.e. particle-steps per second.
//!
//! `cargo bench --bench step`; figures go to BENCHMARKS.md with the machine.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sph::core::Solver;
use sph::core::scene::Scene;
use sph::cpu::{CpuSolver, Executor, Rayon, Serial};
use std::time::Duration;

fn scene(name: &str, particles: u64) -> Scene {
    let base = Scene::from_toml_str(sph::scenes::builtin(name).unwrap_or_default())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    sph::scenes::resized(&base, particles)
}

fn bench_scene<const D: usize>(c: &mut Criterion, name: &str, sizes: &[u64]) {
    let mut group = c.benchmark_group(format!("step/{name}"));
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    for &n in sizes {
        let scene = scene(name, n);
        let particles = scene.particle_count();
        group.throughput(Throughput::Elements(particles));
        run::<D, _>(&mut group, &scene, Serial, particles);
        run::<D, _>(&mut group, &scene, Rayon::global(), particles);
        run_gpu::<D>(&mut group, &scene, particles);
    }
    group.finish();
}

fn run<const D: usize, X: Executor>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    scene: &Scene,
    exec: X,
    particles: u64,
) {
    let name = exec.name();
    let mut solver = CpuSolver::<f32, D, X>::new(scene, exec).unwrap_or_else(|e| panic!("{e}"));
    // A few steps first, so that the flow (not the lattice) is measured.
    for _ in 0..5 {
        solver.step().unwrap_or_else(|e| panic!("{e}"));
    }
    group.bench_function(BenchmarkId::new(format!("{name}-f32"), particles), |b| {
        b.iter(|| solver.step().unwrap_or_else(|e| panic!("{e}")));
    });
}

/// The wgpu backend (lavapipe where there is no GPU: those figures say
/// nothing about GPU speed). Without any Vulkan adapter it is left out,
/// saying so.
fn run_gpu<const D: usize>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    scene: &Scene,
    particles: u64,
) {
    let ctx = match sph::gpu::GpuContext::new() {
        Ok(c) => std::sync::Arc::new(c),
        Err(e) => {
            eprintln!("gpu benchmarks left out: {e}");
            return;
        }
    };
    for (label, mode) in [
        ("gpu-f32", sph::gpu::NeighbourMode::Lists),
        ("gpu-f32-on-the-fly", sph::gpu::NeighbourMode::OnTheFly),
    ] {
        let mut solver = sph::gpu::GpuSolver::<D>::with_mode(scene, ctx.clone(), mode)
            .unwrap_or_else(|e| panic!("{e}"));
        solver.steps(5, None).unwrap_or_else(|e| panic!("{e}"));
        group.bench_function(BenchmarkId::new(label, particles), |b| {
            b.iter(|| solver.step().unwrap_or_else(|e| panic!("{e}")));
        });
    }
}

fn steps(c: &mut Criterion) {
    bench_scene::<2>(c, "dam-break-2d", &[1_000, 10_000, 100_000]);
    bench_scene::<3>(c, "bowl-3d", &[10_000, 100_000]);
}

criterion_group!(benches, steps);
criterion_main!(benches);
