//! The stages of one step, separately: neighbour search (grid, counting
//! sort, CSR lists, wall samples), density and pressure, forces. f32,
//! dam-break-2d and bowl-3d at 1e5 particles, serial and rayon.
//!
//! `cargo bench --bench stages`

#![allow(clippy::print_stdout)] // a benchmark reports

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sph::core::Solver;
use sph::core::scene::Scene;
use sph::cpu::{CpuSolver, Executor, Rayon, Serial};
use std::time::Duration;

fn stages_of<const D: usize, X: Executor>(c: &mut Criterion, name: &str, exec: X) {
    let base = Scene::from_toml_str(sph::scenes::builtin(name).unwrap_or_default())
        .unwrap_or_else(|e| panic!("{e}"));
    let scene = sph::scenes::resized(&base, 100_000);
    let particles = scene.particle_count();
    let label = format!("{}-f32", exec.name());
    let mut s = CpuSolver::<f32, D, X>::new(&scene, exec).unwrap_or_else(|e| panic!("{e}"));
    for _ in 0..5 {
        s.step().unwrap_or_else(|e| panic!("{e}"));
    }
    let mut group = c.benchmark_group(format!("stages/{name}"));
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    group.throughput(Throughput::Elements(particles));
    s.neighbour_stage();
    s.density_stage();
    group.bench_function(
        BenchmarkId::new(format!("neighbours/{label}"), particles),
        |b| b.iter(|| s.neighbour_stage()),
    );
    group.bench_function(
        BenchmarkId::new(format!("density/{label}"), particles),
        |b| b.iter(|| s.density_stage()),
    );
    group.bench_function(
        BenchmarkId::new(format!("forces/{label}"), particles),
        |b| b.iter(|| s.force_stage()),
    );
    println!("{name}: mean neighbours {:.1}", s.neighbours().stats().mean);
    group.finish();
}

fn stages(c: &mut Criterion) {
    stages_of::<2, _>(c, "dam-break-2d", Serial);
    stages_of::<2, _>(c, "dam-break-2d", Rayon::global());
    stages_of::<3, _>(c, "bowl-3d", Serial);
    stages_of::<3, _>(c, "bowl-3d", Rayon::global());
}

criterion_group!(benches, stages);
criterion_main!(benches);
