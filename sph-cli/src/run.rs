//! `sph run`: the run loop, its output and its summary.

use crate::cli::{BackendArg, FormatArg, PrecisionArg, RunArgs};
use crate::error::{CliError, input};
use crate::memory_check;
use crate::output::{Summary, csv, pvd, vtp, write_atomic};
use crate::progress::Progress;
use crate::run_dir::{RunDir, safe_name};
use crate::scene_source::load_checked;
use crate::signals::{self, Signals};
use sph::core::scene::{BoundaryModel, Scene, TimeStep};
use sph::core::{Solver, SolverError};
use sph::{AnySolver, Backend, Precision, SolverBuilder};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The most rayon threads `--threads` may ask for.
pub const MAX_THREADS: usize = 4096;

/// The share of particle-steps, over one frame interval, above which the
/// non-penetration guard's acting is reported as a warning: the guard is a
/// last resort, and a run that leans on it is not computing wall physics.
pub const GUARD_WARNING_SHARE: f64 = 0.10;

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
    signals: Signals,
}

/// Runs `sph run`.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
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
    let mut scene = load_checked(&args.scene, &args.set, &|s| {
        if args.skip_memory_check {
            Ok(())
        } else {
            memory_check::check(s, backend, precision)
        }
    })?
    .scene;
    if let Some(k) = args.every {
        if k == 0 {
            return Err(input("--every: must be >= 1 (steps between frames), got 0"));
        }
        scene.output.every = k;
    }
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
    check_threads(args.threads)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(safe_name(&scene.name)));
    // The signals are ours from here: a SIGTERM while the solver is built
    // ends the run before its first step, with the earlier run untouched.
    let signals = Signals::install();
    let dir = RunDir::claim(&out)?;
    dir.check_reuse(args.force)?;
    dir.check_writable()?;
    let resolved = scene.to_toml_string().map_err(input)?;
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
    let solver = builder.build_any(&scene).map_err(|e| {
        if is_input_error(&e) {
            input(format!("cannot build the {backend} solver: {e}"))
        } else {
            CliError::Run(format!("cannot build the {backend} solver: {}", chain(&e)))
        }
    })?;
    if let Some(sig) = signals.received() {
        return Err(CliError::Interrupted(
            sig,
            format!(
                "{} before the first step; {} is as it was",
                signals::name(sig),
                out.display()
            ),
        ));
    }
    // Only now, with a solver that runs, does an earlier run give way.
    dir.clear_earlier_run()?;
    let scene_path = out.join("scene.toml");
    write_atomic(&scene_path, resolved.as_bytes()).map_err(|e| io_error(&scene_path, &e))?;
    let ctx = Context {
        scene,
        out,
        formats: args.formats(),
        stop,
        backend,
        precision,
        threads,
        quiet: args.quiet,
        signals,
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

/// `--threads` within `1..=MAX_THREADS`.
pub fn check_threads(threads: Option<usize>) -> Result<(), CliError> {
    match threads {
        Some(0) => Err(input("--threads: must be >= 1, got 0")),
        Some(t) if t > MAX_THREADS => {
            let cores = std::thread::available_parallelism().map_or(1, usize::from);
            Err(input(format!(
                "--threads: at most {MAX_THREADS}, got {t} (this machine has {cores} cores; leave --threads out to use them all)"
            )))
        }
        _ => Ok(()),
    }
}

/// Whether a solver error is the input's fault (exit 2): the scene or a
/// parameter, a choice the backend lacks, or a size the device cannot hold.
fn is_input_error(e: &SolverError) -> bool {
    matches!(
        e,
        SolverError::Unsupported(_)
            | SolverError::Parameter(_)
            | SolverError::InvalidScene(_)
            | SolverError::Capacity { .. }
    )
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

/// The guard's share of particle-steps per frame interval, and the warning
/// it earns above [`GUARD_WARNING_SHARE`].
struct GuardWatch {
    activations: u64,
    step: u64,
    time: f64,
    /// Intervals over the threshold: (from, to, share).
    over: Vec<(f64, f64, f64)>,
}

impl GuardWatch {
    fn new() -> Self {
        GuardWatch {
            activations: 0,
            step: 0,
            time: 0.0,
            over: Vec::new(),
        }
    }

    /// Records the interval since the last call; the first one over the
    /// threshold is announced on stderr at once.
    fn interval(&mut self, stats: &sph::core::StepStats, particles: usize, scene: &Scene) {
        let steps = stats.step.saturating_sub(self.step);
        if steps > 0 && particles > 0 {
            let acted = stats.guard_activations.saturating_sub(self.activations);
            let share = acted as f64 / (steps as f64 * particles as f64);
            if share > GUARD_WARNING_SHARE {
                if self.over.is_empty() {
                    crate::note(&format!(
                        "warning: {}",
                        guard_warning(share, self.time, stats.time, scene)
                    ));
                }
                self.over.push((self.time, stats.time, share));
            }
        }
        self.activations = stats.guard_activations;
        self.step = stats.step;
        self.time = stats.time;
    }

    /// The summary's warning, if any interval was over the threshold.
    fn warning(&self, scene: &Scene) -> Option<String> {
        let worst =
            self.over
                .iter()
                .copied()
                .fold(None, |w: Option<(f64, f64, f64)>, x| match w {
                    Some(w) if w.2 >= x.2 => Some(w),
                    _ => Some(x),
                })?;
        Some(format!(
            "{} frame interval(s) over {:.0} %; the worst: {}",
            self.over.len(),
            100.0 * GUARD_WARNING_SHARE,
            guard_warning(worst.2, worst.0, worst.1, scene)
        ))
    }
}

/// What the guard's share says, with the advice that fits the scene.
fn guard_warning(share: f64, from: f64, to: f64, scene: &Scene) -> String {
    let mut advice = Vec::new();
    match scene.time.step {
        TimeStep::Fixed { dt } => {
            let c = scene.sound_speed();
            let h = scene.physics.smoothing_length;
            let cfl = 0.4 * h / c;
            if dt > cfl {
                advice.push(format!(
                    "the fixed time step dt = {dt:.3e} s is above the acoustic limit 0.4 h / c = {cfl:.3e} s \
                     (c = {c:.3e} m/s): use time.step = {{ type = \"cfl\" }} or a smaller dt"
                ));
            } else {
                advice.push(format!(
                    "use CFL time stepping (time.step = {{ type = \"cfl\" }}) in place of the fixed dt = {dt:.3e} s"
                ));
            }
        }
        TimeStep::Cfl { .. } => advice.push(
            "lower time.step.lambda_f and lambda_v (smaller steps) or soften the equation of state \
             (physics.eos.stiffness or sound_speed)"
                .to_owned(),
        ),
    }
    match scene.boundary.model {
        BoundaryModel::Penalty { stiffness, .. } => advice.push(format!(
            "stiffen the penalty walls (boundary.model.stiffness = {stiffness:.3e}) or use \
             boundary.model = {{ type = \"density-map\" }}"
        )),
        BoundaryModel::None => advice.push(
            "give the walls a model (boundary.model = { type = \"density-map\" }): without one only \
             the guard keeps the fluid in"
                .to_owned(),
        ),
        BoundaryModel::DensityMap { .. } => {}
    }
    format!(
        "the non-penetration guard acted on {:.1} % of particle-steps between t = {from:.4e} s and \
         t = {to:.4e} s: particles are pushed through the walls and the guard, a last resort, \
         holds them; near the walls the result is not physics. To fix: {}",
        100.0 * share,
        advice.join("; or ")
    )
}

fn drive<const D: usize>(mut solver: Box<dyn Solver<D>>, ctx: &Context) -> Result<(), CliError> {
    let start = Instant::now();
    let mut frames = Frames {
        ctx,
        series: Vec::new(),
        count: 0,
        last_step: None,
    };
    let mut progress = Progress::new(ctx.quiet);
    let every = ctx.scene.output.every;
    let n = solver.len() as f64;
    let mut stepping = Duration::ZERO;
    let mut steps = 0u64;
    let mut last_step = 0u64;
    let mut failure: Option<CliError> = None;
    let mut signal: Option<i32> = None;
    let mut guard = GuardWatch::new();
    if let Err(e) = frames.write(solver.as_ref()) {
        failure = Some(e);
    }
    while failure.is_none() && !done(ctx.stop, solver.as_ref(), steps) {
        if let Some(sig) = ctx.signals.received() {
            signal = Some(sig);
            break;
        }
        // Steps up to the next frame (at most BATCH, so that progress and
        // signals are seen), in one call: the GPU runs them as one batch.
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
                    guard.interval(&stats, solver.len(), &ctx.scene);
                    if let Err(e) = frames.write(solver.as_ref()) {
                        failure = Some(e);
                        break;
                    }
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
                let message = format!(
                    "the run failed: {}\nThe last good state is frame {:06} in {}.",
                    chain(&e),
                    solver.stats().step,
                    ctx.out.display()
                );
                failure = Some(if is_input_error(&e) {
                    input(message)
                } else {
                    CliError::Run(message)
                });
                break;
            }
        }
    }
    // The last (good) state is always a frame, unless writing is what
    // failed.
    if failure.is_none()
        && let Err(e) = frames.write(solver.as_ref())
    {
        failure = Some(e);
    }
    let stats = solver.stats();
    guard.interval(&stats, solver.len(), &ctx.scene);
    let wall_s = stepping.as_secs_f64();
    let status = if failure.is_some() {
        "failed"
    } else if signal.is_some() {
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
        interrupted: signal.is_some(),
        signal: signal.map(signals::name),
        error: failure.as_ref().map(ToString::to_string),
        warnings: guard.warning(&ctx.scene).into_iter().collect(),
        total_wall_s: start.elapsed().as_secs_f64(),
    };
    let path = ctx.out.join("summary.json");
    let json = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Run(e.to_string()))?;
    let written = write_atomic(&path, json.as_bytes()).map_err(|e| io_error(&path, &e));
    progress.finish(&format!(
        "{status}: {} steps, t = {:.6e}, {} frames in {}, {:.3e} particle-steps/s",
        stats.step,
        solver.time(),
        frames.count,
        ctx.out.display(),
        summary.particle_steps_per_s
    ));
    match (failure, written) {
        (Some(e), Ok(())) => Err(e),
        (Some(e), Err(w)) => Err(CliError::Run(format!("{e}\nand the summary: {w}"))),
        (None, Err(w)) => Err(w),
        (None, Ok(())) => match signal {
            Some(sig) => Err(CliError::Interrupted(
                sig,
                format!(
                    "{} at step {}; the run directory {} is complete up to it",
                    signals::name(sig),
                    stats.step,
                    ctx.out.display()
                ),
            )),
            None => Ok(()),
        },
    }
}
