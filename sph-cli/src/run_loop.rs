//! The run loop of `sph run`: steps in batches, frames, checkpoints,
//! signals, and the summary that every ending writes.

use crate::cli::FormatArg;
use crate::error::{CliError, input};
use crate::output::{PressureSolves, Summary, csv, pvd, vtp, write_atomic};
use crate::probe_log::ProbeLog;
use crate::progress::Progress;
use crate::resume::{self, RunRecord};
use crate::run::{chain, is_input_error};
use crate::signals::{self, Signals};
use sph::core::scene::Scene;
use sph::core::scene::{LinearSolver, PressureSolver};
use sph::core::{Solver, StepStats};
use sph::{Backend, Precision};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// When this invocation's loop ends.
#[derive(Clone, Copy, Debug)]
pub enum Stop {
    /// After this many steps.
    Steps(u64),
    /// At this simulated time.
    Time(f64),
}

/// Everything the loop needs besides the solver.
pub struct Context {
    /// The scene.
    pub scene: Scene,
    /// The scene as TOML, for checkpoints.
    pub resolved: String,
    /// The run directory.
    pub out: PathBuf,
    /// Frame formats.
    pub formats: Vec<FormatArg>,
    /// Where this invocation stops.
    pub stop: Stop,
    /// Backend.
    pub backend: Backend,
    /// Precision.
    pub precision: Precision,
    /// Threads used.
    pub threads: usize,
    /// No progress output.
    pub quiet: bool,
    /// The signals that end the run.
    pub signals: Signals,
    /// Frames between checkpoints.
    pub checkpoint_every: usize,
}

/// Whether simulated time `now` has reached `t`.
pub fn reached(t: f64, now: f64) -> bool {
    t - now <= 1e-12 * t.abs().max(1.0)
}

/// A write error on `path`.
pub fn io_error(path: &Path, e: &std::io::Error) -> CliError {
    CliError::Run(format!("cannot write {}: {e}", path.display()))
}

/// Frame output of one run, kept in the run's record.
struct Frames<'a> {
    ctx: &'a Context,
    record: RunRecord,
}

impl Frames<'_> {
    fn write<const D: usize>(&mut self, solver: &dyn Solver<D>) -> Result<(), CliError> {
        if self.record.last_frame_step == Some(solver.stats().step) {
            return Ok(());
        }
        let snap = solver.snapshot().map_err(|e| CliError::Run(chain(&e)))?;
        let stem = format!("frame_{:06}", snap.step);
        for f in &self.ctx.formats {
            match f {
                FormatArg::Vtk => {
                    let rel = format!("frames/{stem}.vtp");
                    let path = self.ctx.out.join(&rel);
                    write_atomic(&path, vtp(&snap).as_bytes()).map_err(|e| io_error(&path, &e))?;
                    self.record.series.push((snap.time, rel));
                    let series = self.ctx.out.join("frames.pvd");
                    write_atomic(&series, pvd(&self.record.series).as_bytes())
                        .map_err(|e| io_error(&series, &e))?;
                }
                FormatArg::Csv => {
                    let path = self.ctx.out.join(format!("frames/{stem}.csv"));
                    write_atomic(&path, csv(&snap).as_bytes()).map_err(|e| io_error(&path, &e))?;
                }
            }
        }
        self.record.frames += 1;
        self.record.last_frame_step = Some(snap.step);
        Ok(())
    }

    /// Writes the checkpoint of `solver`'s state with the record so far
    /// (the probe log's once its rows are on disk).
    fn checkpoint<const D: usize>(
        &mut self,
        solver: &dyn Solver<D>,
        probes: Option<&ProbeLog>,
    ) -> Result<u64, CliError> {
        if let Some(log) = probes {
            self.record.probes = log.record()?;
        }
        let ctx = self.ctx;
        resume::write(
            &ctx.out,
            solver,
            (
                &ctx.resolved,
                ctx.backend.name(),
                precision_name(ctx.precision),
            ),
            &self.record,
        )?;
        Ok(solver.stats().step)
    }
}

/// `f32` or `f64`, as summaries and checkpoints name a precision.
pub fn precision_name(p: Precision) -> &'static str {
    match p {
        Precision::F32 => "f32",
        Precision::F64 => "f64",
    }
}

/// Most steps the run loop asks for in one call.
const BATCH: u64 = 64;

fn done<const D: usize>(stop: Stop, solver: &dyn Solver<D>, steps: u64) -> bool {
    match stop {
        Stop::Steps(n) => steps >= n,
        Stop::Time(t) => reached(t, solver.time()),
    }
}

/// Runs `solver` from the state `record` describes (a new run's empty one,
/// or a checkpoint's) to `ctx.stop`, writing frames, checkpoints and, at
/// every ending, the summary.
pub fn drive<const D: usize>(
    mut solver: Box<dyn Solver<D>>,
    ctx: &Context,
    record: RunRecord,
    mut probes: Option<ProbeLog>,
) -> Result<(), CliError> {
    let start = Instant::now();
    let (base_stepping, base_steps) = (record.stepping_s, record.steps);
    let mut frames = Frames { ctx, record };
    let mut progress = Progress::new(ctx.quiet);
    let every = frames.record.every.max(1);
    let n = solver.len() as f64;
    let mut stepping = Duration::ZERO;
    let mut steps = 0u64;
    let mut last_step = solver.stats().step;
    let mut failure: Option<CliError> = None;
    let mut signal: Option<i32> = None;
    let mut checkpoint_step = None;
    // Whether writing a frame is what failed (then no last frame is tried).
    let mut frame_failed = false;
    if let Err(e) = frames.write(solver.as_ref()) {
        failure = Some(e);
        frame_failed = true;
    }
    // A new run's step 0 (a resumed run's state was sampled before).
    if let Some(log) = probes.as_mut()
        && let Err(e) = log.sample(solver.as_mut())
    {
        failure.get_or_insert(e);
    }
    let book = |frames: &mut Frames<'_>, stepping: Duration, steps: u64| {
        frames.record.stepping_s = base_stepping + stepping.as_secs_f64();
        frames.record.steps = base_steps + steps;
    };
    while failure.is_none() && !done(ctx.stop, solver.as_ref(), steps) {
        if let Some(sig) = ctx.signals.received() {
            signal = Some(sig);
            break;
        }
        // Steps up to the next frame (at most BATCH, so that progress and
        // signals are seen), in one call: the GPU runs them as one batch.
        let mut batch = (every - last_step % every).min(BATCH);
        if let Some(log) = &probes {
            batch = batch.min(log.steps_until_due(solver.time(), solver.stats().dt));
        }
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
                if let Some(log) = probes.as_mut()
                    && let Err(e) = log.sample(solver.as_mut())
                {
                    failure = Some(e);
                    break;
                }
                if stats.step.is_multiple_of(every) {
                    frames
                        .record
                        .guard
                        .interval(&stats, solver.len(), &ctx.scene);
                    if let Err(e) = frames.write(solver.as_ref()) {
                        failure = Some(e);
                        frame_failed = true;
                        break;
                    }
                    if frames.record.frames.is_multiple_of(ctx.checkpoint_every) {
                        book(&mut frames, stepping, steps);
                        match frames.checkpoint(solver.as_ref(), probes.as_ref()) {
                            Ok(step) => checkpoint_step = Some(step),
                            Err(e) => {
                                failure = Some(e);
                                break;
                            }
                        }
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
                    &solve_line(&ctx.scene, &stats),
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
    // The last (good) state is always a frame and a checkpoint, unless
    // writing a frame is what failed: a solver's failure leaves its last
    // good state, which the failure's message names as a frame.
    if !frame_failed && let Err(e) = frames.write(solver.as_ref()) {
        failure = Some(match failure {
            Some(f) => CliError::Run(format!("{f}\nand the last frame: {e}")),
            None => e,
        });
    }
    let stats = solver.stats();
    frames
        .record
        .guard
        .interval(&stats, solver.len(), &ctx.scene);
    book(&mut frames, stepping, steps);
    match frames.checkpoint(solver.as_ref(), probes.as_ref()) {
        Ok(step) => checkpoint_step = Some(step),
        Err(e) => {
            failure = Some(match failure {
                Some(f) => CliError::Run(format!("{f}\nand the checkpoint: {e}")),
                None => e,
            });
        }
    }
    let record = &frames.record;
    let wall_s = record.stepping_s;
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
        precision: precision_name(ctx.precision).to_owned(),
        dim: D,
        particles: solver.len(),
        steps: stats.step,
        sim_time: solver.time(),
        wall_s,
        particle_steps_per_s: if wall_s > 0.0 {
            n * record.steps as f64 / wall_s
        } else {
            0.0
        },
        threads: ctx.threads,
        dt_min: stats.dt_min,
        dt_max: stats.dt_max,
        max_density_error: stats.max_density_error,
        particles_outside: stats.particles_outside,
        guard_activations: stats.guard_activations,
        pressure_solves: pressure_solves(&ctx.scene, &stats),
        frames: record.frames,
        status: status.to_owned(),
        interrupted: signal.is_some(),
        signal: signal.map(signals::name),
        error: failure.as_ref().map(ToString::to_string),
        warnings: record
            .guard
            .warning(&ctx.scene)
            .into_iter()
            .chain(unconverged_warning(&ctx.scene, &stats))
            .collect(),
        checkpoint_step,
        resumed_at: record.resumed_at.clone(),
        total_wall_s: start.elapsed().as_secs_f64(),
    };
    let path = ctx.out.join("summary.json");
    let json = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Run(e.to_string()))?;
    let written = write_atomic(&path, json.as_bytes()).map_err(|e| io_error(&path, &e));
    progress.finish(&format!(
        "{status}: {} steps, t = {:.6e}, {} frames in {}, {:.3e} particle-steps/s",
        stats.step,
        solver.time(),
        record.frames,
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
                    "{} at step {}; the run directory {} is complete up to it (sph run --resume {} goes on)",
                    signals::name(sig),
                    stats.step,
                    ctx.out.display(),
                    ctx.out.display()
                ),
            )),
            None => Ok(()),
        },
    }
}

/// The scene's DFSPH settings, if it runs DFSPH.
fn dfsph(scene: &Scene) -> Option<(LinearSolver, u32)> {
    match scene.physics.pressure {
        PressureSolver::Dfsph {
            linear_solver,
            max_iterations,
            ..
        } => Some((linear_solver, max_iterations)),
        PressureSolver::StateEquation => None,
    }
}

/// The progress line's DFSPH part: the latest step's iterations and errors.
fn solve_line(scene: &Scene, stats: &StepStats) -> String {
    if dfsph(scene).is_none() {
        return String::new();
    }
    let (v, d) = (&stats.divergence_solve, &stats.density_solve);
    format!(
        "  dt {:.2e}  divergence {} it {:.1e}  density {} it {:.1e}{}",
        stats.dt,
        v.iterations,
        v.error,
        d.iterations,
        d.error,
        if stats.unconverged_solves > 0 {
            format!("  ({} unconverged)", stats.unconverged_solves)
        } else {
            String::new()
        }
    )
}

/// summary.json's `pressure_solves`.
fn pressure_solves(scene: &Scene, stats: &StepStats) -> Option<PressureSolves> {
    let (solver, _) = dfsph(scene)?;
    Some(PressureSolves {
        linear_solver: solver.name().to_owned(),
        iterations: stats.solve_iterations,
        iterations_per_step: stats.solve_iterations as f64 / stats.step.max(1) as f64,
        unconverged: stats.unconverged_solves,
        last_divergence: (
            stats.divergence_solve.iterations,
            stats.divergence_solve.error,
        ),
        last_density: (stats.density_solve.iterations, stats.density_solve.error),
    })
}

/// A warning where pressure solves stopped at their iteration limit.
fn unconverged_warning(scene: &Scene, stats: &StepStats) -> Option<String> {
    let (_, max) = dfsph(scene)?;
    (stats.unconverged_solves > 0).then(|| {
        format!(
            "{} of {} pressure solves stopped at max_iterations = {max} short of their tolerance \
             (the last step's errors: divergence {:.2e}, density {:.2e}): raise \
             physics.pressure.max_iterations, or lower time.step.dt_max or lambda_v",
            stats.unconverged_solves,
            2 * stats.step,
            stats.divergence_solve.error,
            stats.density_solve.error
        )
    })
}
