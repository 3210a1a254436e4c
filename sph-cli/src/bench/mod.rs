//! `sph bench`: time against particle count and against number of steps
//! (the write-up's two figures), for chosen scenes and backends; CSV, SVG
//! plots and a Markdown summary with the log-log slope, particle-steps/s
//! and rayon efficiency.

pub mod machine;
mod plot;
mod summary;

pub use summary::fit;

use crate::cli::{BackendArg, BenchArgs, PrecisionArg};
use crate::error::{CliError, input};
use crate::output::write_atomic;
use crate::scene_source::load;
use sph::core::scene::Scene;
use sph::core::{Solver, SolverError, StageTime, stage_time_between};
use sph::{AnySolver, Backend, Precision, SolverBuilder};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// One timing of the particle sweep.
#[derive(Clone, Debug)]
pub struct SizePoint {
    /// Scene name.
    pub scene: String,
    /// Backend label (`serial`, `rayon`, `gpu`).
    pub backend: &'static str,
    /// Particles actually placed.
    pub particles: u64,
    /// Timed steps.
    pub steps: u64,
    /// Wall time of the timed steps (s).
    pub wall_s: f64,
    /// Each stage's time over the timed steps (empty for backends that do
    /// not time their stages).
    pub stages: Vec<StageTime>,
}

impl SizePoint {
    /// Milliseconds per step.
    pub fn ms_per_step(&self) -> f64 {
        1e3 * self.wall_s / self.steps as f64
    }

    /// Particle-steps per second.
    pub fn throughput(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.wall_s
    }
}

/// One timing of the step sweep: building the solver and taking `steps`.
#[derive(Clone, Debug)]
pub struct StepPoint {
    /// Scene name.
    pub scene: String,
    /// Backend label.
    pub backend: &'static str,
    /// Particles.
    pub particles: u64,
    /// Steps taken.
    pub steps: u64,
    /// Wall time, building included (s).
    pub wall_s: f64,
}

/// What a bench ran with, for the report.
pub struct Setup {
    /// Precision of the CPU backends.
    pub precision: Precision,
    /// Rayon threads.
    pub threads: usize,
    /// Steps timed per size.
    pub measure_steps: u64,
    /// The memory bandwidth on one thread and on `threads`, when measured.
    pub bandwidth: Vec<machine::Bandwidth>,
    /// The arithmetic peak on one thread and on `threads`, measured with it.
    pub flops: Vec<machine::Flops>,
}

/// Runs `sph bench`.
pub fn bench(args: &BenchArgs) -> Result<(), CliError> {
    let scenes: Vec<Scene> = args
        .scene
        .iter()
        .map(|s| load(s, &[]).map(|l| l.scene))
        .collect::<Result<_, _>>()?;
    if let Some(&bad) = args
        .particles
        .iter()
        .find(|&&n| !(n >= 1.0 && n.is_finite()))
    {
        return Err(input(format!("--particles: each must be >= 1, got {bad}")));
    }
    if args.steps.contains(&0) {
        return Err(input("--steps: each must be >= 1, got 0"));
    }
    if args.measure_steps == 0 {
        return Err(input("--measure-steps: must be >= 1, got 0"));
    }
    crate::run::check_threads(args.threads)?;
    let precision = match args.precision {
        PrecisionArg::F32 => Precision::F32,
        PrecisionArg::F64 => Precision::F64,
    };
    // Every size must fit before the first is timed.
    for scene in &scenes {
        for &b in &args.backend {
            let (backend, p) = backend_and_precision(b, precision);
            for &n in &args.particles {
                let resized = sph::scenes::resized(scene, n as u64);
                crate::memory_check::check(&resized, backend, p)
                    .map_err(|e| input(format!("--particles {n}: {e}")))?;
            }
        }
    }
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let mut backends = args.backend.clone();
    backends.dedup();
    std::fs::create_dir_all(&args.out).map_err(|e| {
        input(format!(
            "--out {}: cannot create the directory: {e}",
            args.out.display()
        ))
    })?;
    // One device for every GPU run: the resized scenes share its compiled
    // pipelines (their shaders differ only in uniform parameters).
    let gpu = if backends.contains(&BackendArg::Gpu) {
        Some(std::sync::Arc::new(
            sph::gpu::GpuContext::new().map_err(|e| CliError::Run(format!("bench on gpu: {e}")))?,
        ))
    } else {
        None
    };
    let (mut bandwidth, mut flops) = (Vec::new(), Vec::new());
    if args.bandwidth_mib > 0 {
        let mut counts = vec![1, threads];
        counts.dedup();
        for t in counts {
            let b = machine::measure(t, args.bandwidth_mib).map_err(CliError::Run)?;
            if !args.quiet {
                eprintln!(
                    "memory bandwidth, {t} thread(s), {} MiB arrays: copy {:.2} GB/s, triad {:.2} GB/s",
                    b.mib, b.copy_gbs, b.triad_gbs
                );
            }
            bandwidth.push(b);
            let f = machine::peak_flops(t).map_err(CliError::Run)?;
            if !args.quiet {
                eprintln!(
                    "arithmetic peak, {t} thread(s): f32 {:.2} GFLOP/s, f64 {:.2} GFLOP/s",
                    f.f32_gflops, f.f64_gflops
                );
            }
            flops.push(f);
        }
    }
    let mut sizes = Vec::new();
    let mut steps = Vec::new();
    for scene in &scenes {
        for &b in &backends {
            let mut builder = builder(b, precision, args.threads);
            if let (BackendArg::Gpu, Some(ctx)) = (b, &gpu) {
                builder = builder.gpu_context(std::sync::Arc::clone(ctx));
            }
            for &n in &args.particles {
                let s = sph::scenes::resized(scene, n as u64);
                let point = time_size(&builder, &s, args.measure_steps)?;
                if !args.quiet {
                    eprintln!(
                        "{} {} {:>9} particles: {:9.3} ms/step, {:.3e} particle-steps/s",
                        point.scene,
                        point.backend,
                        point.particles,
                        point.ms_per_step(),
                        point.throughput()
                    );
                }
                sizes.push(point);
            }
            let middle = args.particles[args.particles.len() / 2] as u64;
            let s = sph::scenes::resized(scene, middle);
            for &k in &args.steps {
                let point = time_steps(&builder, &s, k)?;
                if !args.quiet {
                    eprintln!(
                        "{} {} {:>9} particles, {k:>5} steps: {:.3} s",
                        point.scene, point.backend, point.particles, point.wall_s
                    );
                }
                steps.push(point);
            }
        }
    }
    let setup = Setup {
        precision,
        threads,
        measure_steps: args.measure_steps,
        bandwidth,
        flops,
    };
    write_outputs(&args.out, &sizes, &steps, &setup)?;
    let report = summary::markdown(&sizes, &steps, &setup);
    if !args.quiet {
        #[allow(clippy::print_stdout)] // the command's output
        {
            println!("{report}");
        }
    }
    Ok(())
}

/// The backend of `b`, and the precision it computes in (the GPU's is f32).
fn backend_and_precision(b: BackendArg, precision: Precision) -> (Backend, Precision) {
    match b {
        BackendArg::Serial => (Backend::Serial, precision),
        BackendArg::Rayon => (Backend::Rayon, precision),
        BackendArg::Gpu => (Backend::Gpu, Precision::F32),
    }
}

fn builder(b: BackendArg, precision: Precision, threads: Option<usize>) -> SolverBuilder {
    let (backend, precision) = backend_and_precision(b, precision);
    let builder = SolverBuilder::new(backend, precision);
    match (threads, backend) {
        (Some(t), Backend::Rayon) => builder.threads(t),
        _ => builder,
    }
}

/// What [`solve`] measured: scene, backend, particles, wall time of the
/// timed steps and their stages' times.
type Solved = (String, &'static str, u64, f64, Vec<StageTime>);

/// Steps `k` times a solver for `scene` (2D or 3D).
fn solve(builder: &SolverBuilder, scene: &Scene, warm: u64, k: u64) -> Result<Solved, CliError> {
    let failed = |e: SolverError| {
        CliError::Run(format!(
            "bench of {} on {}: {e}",
            scene.name, builder.backend
        ))
    };
    let (backend, n, wall, stages) = match builder.build_any(scene).map_err(failed)? {
        AnySolver::D2(mut s) => timed(s.as_mut(), warm, k),
        AnySolver::D3(mut s) => timed(s.as_mut(), warm, k),
    }
    .map_err(failed)?;
    Ok((scene.name.clone(), backend, n, wall.max(1e-9), stages))
}

/// `warm` steps, then `k` timed ones: backend, particles, seconds and the
/// timed steps' stage times.
fn timed<const D: usize>(
    s: &mut dyn Solver<D>,
    warm: u64,
    k: u64,
) -> Result<(&'static str, u64, f64, Vec<StageTime>), SolverError> {
    s.steps(warm, None)?;
    let before = s.stage_times();
    let t0 = Instant::now();
    s.steps(k, None)?;
    let wall = t0.elapsed().as_secs_f64();
    let stages = stage_time_between(&before, &s.stage_times());
    Ok((s.backend(), s.len() as u64, wall, stages))
}

fn time_size(builder: &SolverBuilder, scene: &Scene, k: u64) -> Result<SizePoint, CliError> {
    let (name, backend, particles, wall_s, stages) = solve(builder, scene, 2, k)?;
    Ok(SizePoint {
        scene: name,
        backend,
        particles,
        steps: k,
        wall_s,
        stages,
    })
}

fn time_steps(builder: &SolverBuilder, scene: &Scene, k: u64) -> Result<StepPoint, CliError> {
    let t0 = Instant::now();
    let (name, backend, particles, ..) = solve(builder, scene, 0, k)?;
    Ok(StepPoint {
        scene: name,
        backend,
        particles,
        steps: k,
        wall_s: t0.elapsed().as_secs_f64(),
    })
}

fn write_outputs(
    out: &Path,
    sizes: &[SizePoint],
    steps: &[StepPoint],
    setup: &Setup,
) -> Result<(), CliError> {
    let write = |name: &str, bytes: &[u8]| {
        let path = out.join(name);
        write_atomic(&path, bytes)
            .map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))
    };
    // Every CSV row opens with the run's key.
    const KEY: &str = "scene,backend,precision,threads,particles,steps";
    let key = |scene: &str, backend: &str, particles: u64, steps: u64| {
        format!(
            "{scene},{backend},{},{},{particles},{steps}",
            precision_of(backend, setup.precision),
            threads_of(backend, setup.threads)
        )
    };
    let mut csv = format!("{KEY},wall_s,ms_per_step,particle_steps_per_s\n");
    for p in sizes {
        let _ = writeln!(
            csv,
            "{},{:.6e},{:.6e},{:.6e}",
            key(&p.scene, p.backend, p.particles, p.steps),
            p.wall_s,
            p.ms_per_step(),
            p.throughput()
        );
    }
    write("particles.csv", csv.as_bytes())?;
    let mut csv = format!("{KEY},wall_s\n");
    for p in steps {
        let _ = writeln!(
            csv,
            "{},{:.6e}",
            key(&p.scene, p.backend, p.particles, p.steps),
            p.wall_s
        );
    }
    write("steps.csv", csv.as_bytes())?;
    let mut csv = format!(
        "{KEY},stage,runs,seconds,ms_per_step,share,bytes_per_particle_step,flops_per_particle_step\n"
    );
    for p in sizes {
        let total: f64 = p.stages.iter().map(|s| s.seconds).sum();
        let particle_steps = (p.particles * p.steps).max(1) as f64;
        for s in &p.stages {
            let _ = writeln!(
                csv,
                "{},\"{}\",{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                key(&p.scene, p.backend, p.particles, p.steps),
                s.name,
                s.runs,
                s.seconds,
                1e3 * s.seconds / p.steps as f64,
                if total > 0.0 { s.seconds / total } else { 0.0 },
                s.bytes / particle_steps,
                s.flops / particle_steps
            );
        }
    }
    write("stages.csv", csv.as_bytes())?;
    write("particles.svg", plot::particles(sizes).as_bytes())?;
    write("steps.svg", plot::steps(steps).as_bytes())?;
    write(
        "bench.md",
        summary::markdown(sizes, steps, setup).as_bytes(),
    )?;
    Ok(())
}

/// The precision a backend ran in.
pub fn precision_of(backend: &str, cpu: Precision) -> &'static str {
    match (backend, cpu) {
        ("gpu", _) | (_, Precision::F32) => "f32",
        _ => "f64",
    }
}

/// The threads a backend ran on (the GPU: 0, not a thread count).
pub fn threads_of(backend: &str, threads: usize) -> usize {
    match backend {
        "serial" => 1,
        "rayon" => threads,
        _ => 0,
    }
}
