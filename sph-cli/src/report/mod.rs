//! `sph report`: every choice measured as speed against error, on the dam
//! break (surge front against Martin & Moyce), the hydrostatic tank
//! (pressure against the exact profile), the Taylor-Green vortex and
//! Poiseuille flow (against their exact solutions) and the Lobovsky dam
//! break (wall pressures against the experiments' band). Writes report.md
//! (conclusions, machine, commit, tables), results.csv, three SVG plots
//! over every case, and the cases' own: the Poiseuille profiles against
//! the series and each Lobovsky sensor over the experiments' median and
//! band (the Taylor-Green convergence is the vortex's line in
//! `error_vs_resolution.svg`).

mod cases;
mod markdown;
mod matrix;
mod plots;

use crate::cli::ReportArgs;
use crate::error::{CliError, input};
use crate::output::write_atomic;
use matrix::{Measure, Plan};
use sph::AnySolver;
use sph::core::Solver;
use std::fmt::Write as _;
use std::time::Instant;

/// One finished (or failed) run.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Scene name.
    pub scene: String,
    /// The factor varied.
    pub factor: &'static str,
    /// Its setting.
    pub label: String,
    /// Backend name.
    pub backend: String,
    /// Precision.
    pub precision: &'static str,
    /// Kernel (density).
    pub kernel: String,
    /// Time step.
    pub time_step: String,
    /// Particles.
    pub particles: u64,
    /// Lattice spacing.
    pub dx: f64,
    /// Steps taken.
    pub steps: u64,
    /// Wall time (s), measurement included.
    pub wall_s: f64,
    /// Simulated time reached (s).
    pub sim_s: f64,
    /// The error (front: mean over both series; tank: L2 over the column), or
    /// `None` where the run failed.
    pub error: Option<f64>,
    /// The error's parts, or why the run failed.
    pub detail: String,
    /// The case's own plots (file name, SVG), from its baseline run.
    pub plots: Vec<(String, String)>,
}

impl Outcome {
    /// Particle-steps per second.
    pub fn throughput(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.wall_s.max(1e-9)
    }

    /// Simulated seconds per wall second.
    pub fn speed(&self) -> f64 {
        self.sim_s / self.wall_s.max(1e-9)
    }
}

/// Runs `sph report`.
pub fn report(args: &ReportArgs) -> Result<(), CliError> {
    if args.threads == Some(0) {
        return Err(input("--threads: must be >= 1, got 0"));
    }
    // Before anything is created: a scene the report cannot measure.
    matrix::chosen(&args.scene)?;
    std::fs::create_dir_all(&args.out).map_err(|e| {
        input(format!(
            "--out {}: cannot create the directory: {e}",
            args.out.display()
        ))
    })?;
    let gpu = match sph::gpu::GpuContext::new() {
        Ok(ctx) => Some(ctx.describe()),
        Err(e) => {
            if !args.quiet {
                eprintln!("gpu runs left out: {e}");
            }
            None
        }
    };
    let started = Instant::now();
    let mut plans = matrix::plans(args.quick, gpu.is_some(), &args.scene)?;
    if let Some(t) = args.threads {
        for p in &mut plans {
            if p.builder.backend == sph::Backend::Rayon {
                p.builder = p.builder.clone().threads(t);
            }
        }
    }
    let mut outcomes: Vec<Outcome> = Vec::new();
    let mut k = 0;
    while k < plans.len() {
        let outcome = execute(&plans[k]);
        if !args.quiet {
            eprintln!(
                "{} / {}: {} particles, {} steps, {:.2} s wall, error {}",
                outcome.scene,
                outcome.label,
                outcome.particles,
                outcome.steps,
                outcome.wall_s,
                outcome
                    .error
                    .map_or_else(|| outcome.detail.clone(), |e| format!("{:.2} %", 100.0 * e))
            );
        }
        if plans[k].factor == "baseline" && outcome.steps > 0 {
            let dt = outcome.sim_s / outcome.steps as f64;
            let extra = matrix::fixed_dt_plans(&plans[k], dt);
            let at = plans[k + 1..]
                .iter()
                .position(|p| p.scene.name != plans[k].scene.name)
                .map_or(plans.len(), |i| k + 1 + i);
            for (j, p) in extra.into_iter().enumerate() {
                plans.insert(at + j, p);
            }
        }
        outcomes.push(outcome);
        k += 1;
    }
    let context = markdown::Context {
        machine: machine(),
        commit: commit(),
        gpu,
        quick: args.quick,
        total_s: started.elapsed().as_secs_f64(),
    };
    let write = |name: &str, bytes: &[u8]| {
        let path = args.out.join(name);
        write_atomic(&path, bytes)
            .map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))
    };
    write("results.csv", csv(&outcomes).as_bytes())?;
    write(
        "error_vs_wall.svg",
        plots::error_vs_wall(&outcomes).as_bytes(),
    )?;
    write(
        "error_vs_resolution.svg",
        plots::error_vs_resolution(&outcomes).as_bytes(),
    )?;
    write(
        "throughput_vs_particles.svg",
        plots::throughput_vs_particles(&outcomes).as_bytes(),
    )?;
    for (name, svg) in outcomes.iter().flat_map(|o| &o.plots) {
        write(name, svg.as_bytes())?;
    }
    let md = markdown::report(&outcomes, &context);
    write("report.md", md.as_bytes())?;
    if !args.quiet {
        eprintln!("report written to {}", args.out.join("report.md").display());
    }
    Ok(())
}

/// Runs one plan and measures it.
fn execute(plan: &Plan) -> Outcome {
    let scene = &plan.scene;
    let mut outcome = Outcome {
        scene: scene.name.clone(),
        factor: plan.factor,
        label: plan.label.clone(),
        backend: format!("{}", plan.builder.backend),
        precision: match plan.builder.precision {
            sph::Precision::F32 => "f32",
            sph::Precision::F64 => "f64",
        },
        kernel: format!("{}", scene.physics.kernels.density),
        time_step: match scene.time.step {
            sph::core::scene::TimeStep::Fixed { dt } => format!("fixed {dt:.2e}"),
            sph::core::scene::TimeStep::Cfl { lambda_v, .. } => format!("CFL l_v {lambda_v}"),
        },
        particles: scene.particle_count(),
        dx: scene.fluid.first().map_or(f64::NAN, |b| b.spacing),
        steps: 0,
        wall_s: 0.0,
        sim_s: 0.0,
        error: None,
        detail: String::new(),
        plots: Vec::new(),
    };
    let t0 = Instant::now();
    let solver = match plan.builder.build_any(scene) {
        Ok(s) => s,
        Err(e) => {
            outcome.detail = format!("not built: {e}");
            return outcome;
        }
    };
    let result = match (solver, plan.measure) {
        (AnySolver::D2(mut s), Measure::Front) => {
            let r = sph::validation::surge_front_error(s.as_mut(), scene, None).map(|f| {
                let mean = f.mean_error.iter().map(|(_, e)| e).sum::<f64>()
                    / f.mean_error.len().max(1) as f64;
                let parts: Vec<String> = f
                    .mean_error
                    .iter()
                    .map(|(series, e)| format!("{series} {:.1} %", 100.0 * e))
                    .collect();
                let speeds: Vec<String> = f
                    .speed_error
                    .iter()
                    .map(|(series, _, e)| format!("{series} {:+.1} %", 100.0 * e))
                    .collect();
                (
                    mean,
                    format!(
                        "{}; front speed dZ/dT {:.3} over T 1.6-3: {}",
                        parts.join(", "),
                        f.speed,
                        speeds.join(", ")
                    ),
                )
            });
            finish(s.as_ref(), r)
        }
        (AnySolver::D2(mut s), Measure::Hydrostatic) => {
            let r = sph::validation::hydrostatic_error::<2>(s.as_mut(), scene, 0.25).map(|m| {
                (
                    m.l2_all,
                    format!(
                        "below 2 h {:.1} %, bottom {:+.1} %, profile {:.1} %, scatter {:.1} %",
                        100.0 * m.l2_2h,
                        100.0 * m.bottom,
                        100.0 * m.l2_profile,
                        100.0 * m.scatter
                    ),
                )
            });
            finish(s.as_ref(), r)
        }
        (AnySolver::D2(mut s), measure) => {
            let plot = plan.factor == "baseline";
            let r = match measure {
                Measure::TaylorGreen => cases::taylor_green(s.as_mut(), scene),
                Measure::Poiseuille => cases::poiseuille(s.as_mut(), scene, plot),
                Measure::Lobovsky => cases::lobovsky(s.as_mut(), scene, plot),
                Measure::Front | Measure::Hydrostatic => Err(sph::core::SolverError::Unsupported(
                    "measured by the arms above".into(),
                )),
            };
            let r = r.map(|m| {
                outcome.plots = m.plots;
                (m.error, m.detail)
            });
            finish(s.as_ref(), r)
        }
        (AnySolver::D3(_), _) => (0, 0.0, Err("3D scenes are not in the report".into())),
    };
    outcome.wall_s = t0.elapsed().as_secs_f64();
    outcome.steps = result.0;
    outcome.sim_s = result.1;
    match result.2 {
        Ok((e, detail)) => {
            outcome.error = Some(e);
            outcome.detail = detail;
        }
        Err(why) => outcome.detail = why,
    }
    outcome
}

type Measured = Result<(f64, String), sph::core::SolverError>;

fn finish(s: &dyn Solver<2>, r: Measured) -> (u64, f64, Result<(f64, String), String>) {
    let stats = s.stats();
    (stats.step, s.time(), r.map_err(|e| format!("failed: {e}")))
}

fn csv(outcomes: &[Outcome]) -> String {
    let mut s = String::from(
        "scene,factor,label,backend,precision,kernel,time_step,particles,dx,steps,wall_s,sim_s,particle_steps_per_s,sim_s_per_wall_s,error,detail\n",
    );
    for o in outcomes {
        let _ = writeln!(
            s,
            "{},{},\"{}\",{},{},{},{},{},{:.6e},{},{:.6e},{:.6e},{:.6e},{:.6e},{},\"{}\"",
            o.scene,
            o.factor,
            o.label,
            o.backend,
            o.precision,
            o.kernel,
            o.time_step,
            o.particles,
            o.dx,
            o.steps,
            o.wall_s,
            o.sim_s,
            o.throughput(),
            o.speed(),
            o.error.map_or(String::new(), |e| format!("{e:.6e}")),
            o.detail.replace('"', "'")
        );
    }
    s
}

/// The CPU model, core count and OS.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let os = std::fs::read_to_string("/etc/os-release")
        .ok()
        .and_then(|t| {
            t.lines().find(|l| l.starts_with("PRETTY_NAME=")).map(|l| {
                l.trim_start_matches("PRETTY_NAME=")
                    .trim_matches('"')
                    .to_owned()
            })
        })
        .unwrap_or_else(|| std::env::consts::OS.into());
    format!("{cpu}, {cores} cores, {os}")
}

/// The git commit of the working directory, marked if it has changes.
fn commit() -> String {
    let run = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
    };
    match run(&["rev-parse", "--short=12", "HEAD"]) {
        Some(hash) => {
            let dirty = run(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("{hash} (with uncommitted changes)")
            } else {
                hash
            }
        }
        None => "unknown (not run in a git checkout)".into(),
    }
}
