//! `sph run`: the run loop, its output and its summary.

use crate::cli::{BackendArg, FormatArg, PrecisionArg, RunArgs};
use crate::error::{CliError, input};
use crate::output::{Summary, csv, pvd, vtp, write_atomic};
use crate::progress::Progress;
use crate::scene_source::load;
use sph::core::scene::Scene;
use sph::core::{Solver, SolverError};
use sph::{AnySolver, Backend, Precision, SolverBuilder};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// When the run ends.
#[derive(Clone, Copy, Debug)]
enum Stop {
    Steps(u64),
    Time(f64),
}

/// Everything the loop needs besides the solver.
struct Context {
    scene: Scene,
    out: PathBuf,
    formats: Vec<FormatArg>,
    stop: Stop,
    backend: Backend,
    precision: Precision,
    threads: usize,
    quiet: bool,
    interrupted: Arc<AtomicBool>,
}

/// Runs `sph run`.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let mut scene = load(&args.scene, &args.set)?.scene;
    if let Some(k) = args.every {
        if k == 0 {
            return Err(input("--every: must be >= 1 (steps between frames), got 0"));
        }
        scene.output.every = k;
    }
    let backend = match args.backend {
        BackendArg::Serial => Backend::Serial,
        BackendArg::Rayon => Backend::Rayon,
        BackendArg::Gpu => Backend::Gpu,
    };
    let precision = match (backend, args.precision) {
        (Backend::Gpu, Some(PrecisionArg::F64)) => {
            return Err(input(
                "--precision f64: the gpu backend computes in f32; drop --precision or use --backend serial or rayon",
            ));
        }
        (_, Some(PrecisionArg::F32)) | (Backend::Gpu, None) => Precision::F32,
        _ => Precision::F64,
    };
    let stop = match (args.steps, args.until) {
        (Some(n), _) => Stop::Steps(n),
        (None, Some(t)) if t.is_finite() && t > 0.0 => Stop::Time(t),
        (None, Some(t)) => {
            return Err(input(format!(
                "--until: must be a finite time > 0, got {t}"
            )));
        }
        (None, None) => Stop::Time(scene.time.duration),
    };
    if args.threads == Some(0) {
        return Err(input("--threads: must be >= 1, got 0"));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(&scene.name));
    prepare_dir(&out)?;
    let resolved = scene.to_toml_string().map_err(input)?;
    write_atomic(&out.join("scene.toml"), resolved.as_bytes())
        .map_err(|e| io_error(&out.join("scene.toml"), &e))?;
    let mut builder = SolverBuilder::new(backend, precision);
    if let Some(t) = args.threads {
        builder = builder.threads(t);
    }
    let threads = match backend {
        Backend::Serial => 1,
        _ => args
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from)),
    };
    let solver = builder.build_any(&scene).map_err(|e| match e {
        SolverError::Unsupported(_) | SolverError::Parameter(_) | SolverError::InvalidScene(_) => {
            input(format!("cannot build the {backend} solver: {e}"))
        }
        other => CliError::Run(format!(
            "cannot build the {backend} solver: {}",
            chain(&other)
        )),
    })?;
    let interrupted = Arc::new(AtomicBool::new(false));
    let flag = interrupted.clone();
    // A second handler cannot be installed; in that case Ctrl-C simply
    // ends the process, which atomic writes make safe.
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    let ctx = Context {
        scene,
        out,
        formats: args.formats(),
        stop,
        backend,
        precision,
        threads,
        quiet: args.quiet,
        interrupted,
    };
    match solver {
        AnySolver::D2(s) => drive(s, &ctx),
        AnySolver::D3(s) => drive(s, &ctx),
    }
}

impl RunArgs {
    fn formats(&self) -> Vec<FormatArg> {
        let mut f = self.format.clone();
        f.dedup();
        f
    }
}

/// The error and its sources, joined by ": ".
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cur = c.source();
    }
    s
}

fn io_error(path: &Path, e: &std::io::Error) -> CliError {
    CliError::Run(format!("cannot write {}: {e}", path.display()))
}

/// Creates `out/frames`, removes frames of an earlier run there, and checks
/// that files can be written, before any simulation work.
fn prepare_dir(out: &Path) -> Result<(), CliError> {
    let frames = out.join("frames");
    std::fs::create_dir_all(&frames).map_err(|e| {
        input(format!(
            "--out {}: cannot create the output directory: {e}; choose a writable --out",
            out.display()
        ))
    })?;
    let probe = out.join(".sph-write-test");
    write_atomic(&probe, b"ok").map_err(|e| {
        input(format!(
            "--out {}: the output directory is not writable: {e}; choose a writable --out",
            out.display()
        ))
    })?;
    let _ = std::fs::remove_file(&probe);
    if let Ok(entries) = std::fs::read_dir(&frames) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with("frame_") && (name.ends_with(".vtp") || name.ends_with(".csv")) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    Ok(())
}

/// Frame output of one run.
struct Frames<'a> {
    ctx: &'a Context,
    series: Vec<(f64, String)>,
    count: usize,
    last_step: Option<u64>,
}

impl Frames<'_> {
    fn write<const D: usize>(&mut self, solver: &dyn Solver<D>) -> Result<(), CliError> {
        let snap = solver.snapshot().map_err(|e| CliError::Run(chain(&e)))?;
        if self.last_step == Some(snap.step) {
            return Ok(());
        }
        let stem = format!("frame_{:06}", snap.step);
        for f in &self.ctx.formats {
            match f {
                FormatArg::Vtk => {
                    let rel = format!("frames/{stem}.vtp");
                    let path = self.ctx.out.join(&rel);
                    write_atomic(&path, vtp(&snap).as_bytes()).map_err(|e| io_error(&path, &e))?;
                    self.series.push((snap.time, rel));
                    let series = self.ctx.out.join("frames.pvd");
                    write_atomic(&series, pvd(&self.series).as_bytes())
                        .map_err(|e| io_error(&series, &e))?;
                }
                FormatArg::Csv => {
                    let path = self.ctx.out.join(format!("frames/{stem}.csv"));
                    write_atomic(&path, csv(&snap).as_bytes()).map_err(|e| io_error(&path, &e))?;
                }
            }
        }
        self.count += 1;
        self.last_step = Some(snap.step);
        Ok(())
    }
}

/// Most steps the run loop asks for in one call.
const BATCH: u64 = 64;

fn done<const D: usize>(stop: Stop, solver: &dyn Solver<D>, steps: u64) -> bool {
    match stop {
        Stop::Steps(n) => steps >= n,
        Stop::Time(t) => t - solver.time() <= 1e-12 * t.abs().max(1.0),
    }
}

fn drive<const D: usize>(mut solver: Box<dyn Solver<D>>, ctx: &Context) -> Result<(), CliError> {
    let start = Instant::now();
    let mut frames = Frames {
        ctx,
        series: Vec::new(),
        count: 0,
        last_step: None,
    };
    frames.write(solver.as_ref())?;
    let mut progress = Progress::new(ctx.quiet);
    let every = ctx.scene.output.every;
    let n = solver.len() as f64;
    let mut stepping = Duration::ZERO;
    let mut steps = 0u64;
    let mut last_step = 0u64;
    let mut failure: Option<SolverError> = None;
    let mut interrupted = false;
    while !done(ctx.stop, solver.as_ref(), steps) {
        if ctx.interrupted.load(Ordering::SeqCst) {
            interrupted = true;
            break;
        }
        // Steps up to the next frame (at most BATCH, so that progress and
        // Ctrl-C are seen), in one call: the GPU runs them as one batch.
        let batch = (every - last_step % every).min(BATCH);
        let t0 = Instant::now();
        let result = match ctx.stop {
            Stop::Time(t) => solver.steps(batch, Some(t)),
            Stop::Steps(total) => solver.steps(batch.min(total - steps), None),
        };
        stepping += t0.elapsed();
        match result {
            Ok(stats) => {
                if stats.step == last_step {
                    // No step left to take (the end time is reached to
                    // within the solver's tolerance).
                    break;
                }
                steps += stats.step - last_step;
                last_step = stats.step;
                if stats.step.is_multiple_of(every) {
                    frames.write(solver.as_ref())?;
                }
                let fraction = match ctx.stop {
                    Stop::Steps(total) => steps as f64 / total.max(1) as f64,
                    Stop::Time(t) => solver.time() / t,
                };
                progress.update(
                    fraction,
                    stats.step,
                    solver.time(),
                    n * steps as f64 / stepping.as_secs_f64().max(1e-12),
                );
            }
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
    }
    // The last (good) state is always a frame.
    frames.write(solver.as_ref())?;
    let stats = solver.stats();
    let wall_s = stepping.as_secs_f64();
    let status = if failure.is_some() {
        "failed"
    } else if interrupted {
        "interrupted"
    } else {
        "completed"
    };
    let summary = Summary {
        scene: ctx.scene.name.clone(),
        backend: ctx.backend.name().to_owned(),
        precision: match ctx.precision {
            Precision::F32 => "f32".to_owned(),
            Precision::F64 => "f64".to_owned(),
        },
        dim: D,
        particles: solver.len(),
        steps: stats.step,
        sim_time: solver.time(),
        wall_s,
        particle_steps_per_s: if wall_s > 0.0 {
            n * steps as f64 / wall_s
        } else {
            0.0
        },
        threads: ctx.threads,
        dt_min: stats.dt_min,
        dt_max: stats.dt_max,
        max_density_error: stats.max_density_error,
        particles_outside: stats.particles_outside,
        guard_activations: stats.guard_activations,
        frames: frames.count,
        status: status.to_owned(),
        interrupted,
        error: failure.as_ref().map(|e| chain(e)),
        total_wall_s: start.elapsed().as_secs_f64(),
    };
    let path = ctx.out.join("summary.json");
    let json = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Run(e.to_string()))?;
    write_atomic(&path, json.as_bytes()).map_err(|e| io_error(&path, &e))?;
    progress.finish(&format!(
        "{status}: {} steps, t = {:.6e}, {} frames in {}, {:.3e} particle-steps/s",
        stats.step,
        solver.time(),
        frames.count,
        ctx.out.display(),
        summary.particle_steps_per_s
    ));
    if let Some(e) = failure {
        return Err(CliError::Run(format!(
            "the run failed: {}\nThe last good state is frame {:06} in {}.",
            chain(&e),
            stats.step,
            ctx.out.display()
        )));
    }
    if interrupted {
        return Err(CliError::Interrupted(format!(
            "interrupted at step {}; the run directory {} is complete up to it",
            stats.step,
            ctx.out.display()
        )));
    }
    Ok(())
}
