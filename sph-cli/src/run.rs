//! `sph run`: from the arguments (a scene, or `--resume RUN_DIR`) to a
//! built solver in a run directory it owns; the loop is
//! [`run_loop`](crate::run_loop).

use crate::cli::{BackendArg, FormatArg, PrecisionArg, RunArgs};
use crate::error::{CliError, input};
use crate::guard_watch::GuardWatch;
use crate::memory_check;
use crate::output::{pvd, write_atomic};
use crate::probe_log::{ProbeLog, ProbeRecord};
use crate::resume::{self, Resumed, RunRecord, Target};
use crate::run_dir::{RunDir, safe_name};
use crate::run_loop::{self, Context, Stop, precision_name};
use crate::scene_source::load_checked;
use crate::signals::{self, Signals};
use sph::core::SolverError;
use sph::core::scene::Scene;
use sph::{AnySolver, Backend, Precision, SolverBuilder};
use std::path::{Path, PathBuf};

/// The most rayon threads `--threads` may ask for.
pub const MAX_THREADS: usize = 4096;

/// What to run, where, and from which state.
struct Plan {
    scene: Scene,
    /// The resolved scene as TOML (`scene.toml`, and in checkpoints).
    resolved: String,
    out: PathBuf,
    backend: Backend,
    precision: Precision,
    stop: Stop,
    record: RunRecord,
    /// The checkpoint's state, for `--resume`.
    resumed: Option<Resumed>,
}

/// Runs `sph run`.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    check_threads(args.threads)?;
    if args.checkpoint_every == 0 {
        return Err(input(
            "--checkpoint-every: must be >= 1 (frames between checkpoints), got 0",
        ));
    }
    let plan = match &args.resume {
        Some(dir) => plan_resume(args, dir)?,
        None => plan_new(args)?,
    };
    execute(args, plan)
}

fn backend_of(arg: BackendArg) -> Backend {
    match arg {
        BackendArg::Serial => Backend::Serial,
        BackendArg::Rayon => Backend::Rayon,
        BackendArg::Gpu => Backend::Gpu,
    }
}

/// The plan of a new run.
fn plan_new(args: &RunArgs) -> Result<Plan, CliError> {
    let Some(scene_arg) = &args.scene else {
        return Err(input(
            "give a scene (a built-in name or a TOML file), or --resume RUN_DIR",
        ));
    };
    let backend = backend_of(args.backend.unwrap_or(BackendArg::Rayon));
    let precision = match (backend, args.precision) {
        (Backend::Gpu, Some(PrecisionArg::F64)) => {
            return Err(input(
                "--precision f64: the gpu backend computes in f32; drop --precision or use --backend serial or rayon",
            ));
        }
        (_, Some(PrecisionArg::F32)) | (Backend::Gpu, None) => Precision::F32,
        _ => Precision::F64,
    };
    let mut scene = load_checked(scene_arg, &args.set, &|s| {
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
        (None, Some(t)) => Stop::Time(check_until(t)?),
        (None, None) => Stop::Time(scene.time.duration),
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(safe_name(&scene.name)));
    let mut formats = args.format.clone();
    formats.dedup();
    let record = RunRecord {
        formats: formats.iter().map(|f| f.name().to_owned()).collect(),
        every: scene.output.every,
        target: match stop {
            Stop::Steps(n) => Target::Step(n),
            Stop::Time(t) => Target::Time(t),
        },
        series: Vec::new(),
        frames: 0,
        last_frame_step: None,
        stepping_s: 0.0,
        steps: 0,
        guard: GuardWatch::new(),
        resumed_at: Vec::new(),
        probes: ProbeRecord::default(),
    };
    Ok(Plan {
        resolved: scene.to_toml_string().map_err(input)?,
        scene,
        out,
        backend,
        precision,
        stop,
        record,
        resumed: None,
    })
}

fn check_until(t: f64) -> Result<f64, CliError> {
    if t.is_finite() && t > 0.0 {
        Ok(t)
    } else {
        Err(input(format!(
            "--until: must be a finite time > 0, got {t}"
        )))
    }
}

/// The plan of `--resume dir`: the checkpoint's scene, backend, precision
/// and record; `--until` or `--steps` move the end, which is otherwise
/// the one the run had.
fn plan_resume(args: &RunArgs, dir: &Path) -> Result<Plan, CliError> {
    let resumed = resume::read(dir)?;
    let ck = &resumed.checkpoint;
    let saved_backend = match ck.backend.as_str() {
        "serial" => Backend::Serial,
        "rayon" => Backend::Rayon,
        "gpu" => Backend::Gpu,
        other => {
            return Err(input(format!(
                "--resume {}: the checkpoint names an unknown backend {other:?}",
                dir.display()
            )));
        }
    };
    let saved_precision = match ck.precision.as_str() {
        "f32" => Precision::F32,
        "f64" => Precision::F64,
        other => {
            return Err(input(format!(
                "--resume {}: the checkpoint names an unknown precision {other:?}",
                dir.display()
            )));
        }
    };
    // Serial and rayon take bitwise the same steps: either resumes the
    // other. The GPU's state is its own.
    let backend = match args.backend.map(backend_of) {
        None => saved_backend,
        Some(b) if b == saved_backend => b,
        Some(b) if b != Backend::Gpu && saved_backend != Backend::Gpu => b,
        Some(b) => {
            return Err(input(format!(
                "--backend {b}: the run in {} computed on {saved_backend}, and a {saved_backend} state \
                 resumes on {saved_backend} only{}; drop --backend",
                dir.display(),
                if saved_backend == Backend::Gpu {
                    ""
                } else {
                    " (or on serial and rayon, which agree bitwise)"
                }
            )));
        }
    };
    let precision = match args.precision {
        None => saved_precision,
        Some(p) => {
            let p = match p {
                PrecisionArg::F32 => Precision::F32,
                PrecisionArg::F64 => Precision::F64,
            };
            if p != saved_precision {
                return Err(input(format!(
                    "--precision {}: the run in {} computed in {}, and its state resumes in {} only; drop --precision",
                    precision_name(p),
                    dir.display(),
                    ck.precision,
                    ck.precision
                )));
            }
            p
        }
    };
    let scene = Scene::from_toml_str(&ck.scene).map_err(|e| {
        input(format!(
            "--resume {}: the checkpoint's scene does not load: {e}",
            dir.display()
        ))
    })?;
    if !args.skip_memory_check {
        memory_check::check(&scene, backend, precision)?;
    }
    let (time, step) = (ck.state.time(), ck.state.stats().step);
    let mut record = resumed.record.clone();
    let target = match (args.steps, args.until) {
        (Some(n), _) => Target::Step(step.saturating_add(n)),
        (None, Some(t)) => Target::Time(check_until(t)?),
        (None, None) => record.target,
    };
    let stop = match target {
        Target::Step(k) if k > step => Stop::Steps(k - step),
        Target::Time(t) if !run_loop::reached(t, time) => Stop::Time(t),
        _ => {
            return Err(input(format!(
                "--resume {}: the run is already at step {step}, t = {time:.6e}{}; give --until T beyond it \
                 or --steps N to take it further",
                dir.display(),
                match target {
                    Target::Time(t) if args.until.is_some() => format!(", past --until {t}"),
                    _ => ", its end".to_owned(),
                }
            )));
        }
    };
    record.target = target;
    record.resumed_at.push(step);
    Ok(Plan {
        resolved: ck.scene.clone(),
        scene,
        out: dir.to_owned(),
        backend,
        precision,
        stop,
        record,
        resumed: Some(resumed),
    })
}

/// Claims the run directory, builds the solver (restoring the checkpoint's
/// state on `--resume`), replaces an earlier run only then, and runs.
fn execute(args: &RunArgs, plan: Plan) -> Result<(), CliError> {
    let Plan {
        scene,
        resolved,
        out,
        backend,
        precision,
        stop,
        record,
        resumed,
    } = plan;
    // The signals are ours from here: a SIGTERM while the solver is built
    // ends the run before its first step, with the earlier run untouched.
    let signals = Signals::install();
    let dir = RunDir::claim(&out)?;
    if resumed.is_none() {
        dir.check_reuse(args.force)?;
    }
    dir.check_writable()?;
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
    let mut solver = builder.build_any(&scene).map_err(|e| {
        if is_input_error(&e) {
            input(format!("cannot build the {backend} solver: {e}"))
        } else {
            CliError::Run(format!("cannot build the {backend} solver: {}", chain(&e)))
        }
    })?;
    if let Some(r) = &resumed {
        let state = &r.checkpoint.state;
        let restored = match &mut solver {
            AnySolver::D2(s) => state.get::<2>().map(|st| s.restore_state(st)),
            AnySolver::D3(s) => state.get::<3>().map(|st| s.restore_state(st)),
        };
        let why = match restored {
            Some(Ok(())) => None,
            Some(Err(e)) => Some(e.to_string()),
            None => Some(format!(
                "it holds a {}D state for a {}D scene",
                state.dim(),
                scene.dimension
            )),
        };
        if let Some(why) = why {
            return Err(input(format!(
                "--resume {}: the checkpoint does not fit its scene: {why}; the run cannot go on from it",
                out.display()
            )));
        }
    }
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
    match &resumed {
        None => {
            // Only now, with a solver that runs, does an earlier run give
            // way.
            dir.clear_earlier_run()?;
            let scene_path = out.join("scene.toml");
            write_atomic(&scene_path, resolved.as_bytes())
                .map_err(|e| run_loop::io_error(&scene_path, &e))?;
        }
        Some(r) => {
            // The frames past the checkpoint are the lost tail: the series
            // goes back to the checkpoint's, and they are written again.
            resume::remove_frames_after(&out, r.checkpoint.state.stats().step)?;
            if record.formats.iter().any(|f| f == "vtk") {
                let series = out.join("frames.pvd");
                write_atomic(&series, pvd(&record.series).as_bytes())
                    .map_err(|e| run_loop::io_error(&series, &e))?;
            }
        }
    }
    // A new run's log starts with its header; a resumed one's is cut back
    // to the checkpoint's rows.
    let probes = ProbeLog::open(
        &out,
        &scene,
        (backend.name(), precision_name(precision)),
        record.probes,
    )?;
    let formats = record
        .formats
        .iter()
        .filter_map(|f| FormatArg::from_name(f))
        .collect();
    let ctx = Context {
        scene,
        resolved,
        out,
        formats,
        stop,
        backend,
        precision,
        threads,
        quiet: args.quiet,
        signals,
        checkpoint_every: args.checkpoint_every,
    };
    match solver {
        AnySolver::D2(s) => run_loop::drive(s, &ctx, record, probes),
        AnySolver::D3(s) => run_loop::drive(s, &ctx, record, probes),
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
pub fn is_input_error(e: &SolverError) -> bool {
    matches!(
        e,
        SolverError::Unsupported(_)
            | SolverError::Parameter(_)
            | SolverError::InvalidScene(_)
            | SolverError::Capacity { .. }
    )
}

/// The error and its sources, joined by ": ".
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cur = c.source();
    }
    s
}
