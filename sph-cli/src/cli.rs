//! Command-line syntax (clap derive).

use crate::error::CliError;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// Smoothed-particle hydrodynamics in 2D and 3D.
#[derive(Debug, Parser)]
#[command(name = "sph", version, about, propagate_version = true)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the built-in scenes.
    ///
    /// Example: sph scenes
    Scenes,
    /// Run a scene and write its frames, resolved scene and summary.
    ///
    /// Example: sph run dam-break-2d --until 0.2 --every 50 --format vtk,csv --out runs/db
    Run(RunArgs),
    /// Render a run directory to PNG frames and an animated GIF.
    ///
    /// Example: sph render runs/dam-break-2d --out docs/dam-break-2d.gif --color speed
    Render(RenderArgs),
    /// Time steps against particle count and against number of steps, for
    /// chosen scenes and backends: CSV, SVG plots and bench.md.
    ///
    /// Example: sph bench --scene dam-break-2d --backend serial,rayon --particles 1e3,1e4,1e5
    Bench(BenchArgs),
    /// Measure speed against error: the dam break and the hydrostatic tank
    /// over resolutions, backends, precisions, time steps and kernels;
    /// writes report.md, results.csv and SVG plots.
    ///
    /// Example: sph report --quick --out runs/report
    Report(ReportArgs),
}

/// `sph report` arguments.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Smaller resolutions: minutes, not tens of minutes.
    #[arg(long)]
    pub quick: bool,
    /// The scenes measured, comma separated: dam-break-2d (surge front
    /// against Martin & Moyce), hydrostatic-2d (the exact pressure),
    /// taylor-green-2d and poiseuille-2d (their exact solutions),
    /// dam-break-lobovsky (wall pressures against the experiments).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "dam-break-2d,hydrostatic-2d,taylor-green-2d,poiseuille-2d,dam-break-lobovsky"
    )]
    pub scene: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "runs/report")]
    pub out: PathBuf,
    /// Rayon threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// `sph bench` arguments.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Scenes (built-in names or TOML files), comma separated: by default
    /// the dam break weakly compressible and with DFSPH.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "dam-break-2d,dam-break-2d-dfsph"
    )]
    pub scene: Vec<String>,
    /// Backends, comma separated.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "serial,rayon"
    )]
    pub backend: Vec<BackendArg>,
    /// Precision of the CPU backends (the GPU computes in f32).
    #[arg(long, value_enum, default_value = "f64")]
    pub precision: PrecisionArg,
    /// Particle counts of the size sweep (each scene resized), comma
    /// separated.
    #[arg(long, value_delimiter = ',', default_value = "1e3,3e3,1e4,3e4,1e5,3e5")]
    pub particles: Vec<f64>,
    /// Step counts of the step sweep (at the middle particle count).
    #[arg(long, value_delimiter = ',', default_value = "10,20,40,80")]
    pub steps: Vec<u64>,
    /// Steps timed at each particle count.
    #[arg(long, default_value_t = 20)]
    pub measure_steps: u64,
    /// Rayon threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Size of each of the STREAM kernels' three arrays (MiB), which
    /// measure the memory bandwidth the stages are read against (with the
    /// arithmetic peak); 0 skips both measurements.
    #[arg(long, default_value_t = 256)]
    pub bandwidth_mib: usize,
    /// Output directory.
    #[arg(long, default_value = "runs/bench")]
    pub out: PathBuf,
    /// No progress lines or summary on the terminal.
    #[arg(long)]
    pub quiet: bool,
}

/// What colours the particles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ColorArg {
    /// |v|.
    Speed,
    /// rho.
    Density,
    /// p.
    Pressure,
}

/// `sph render` arguments.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The directory an `sph run` wrote (its --out).
    pub run_dir: PathBuf,
    /// A `.gif` file (PNG frames go beside it, in NAME_frames/) or a
    /// directory (PNG frames and animation.gif). Default: RUN_DIR/render/.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Colour by.
    #[arg(long, value_enum, default_value = "speed")]
    pub color: ColorArg,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600")]
    pub size: String,
    /// 3D: direction from the scene's centre to the camera, x,y,z.
    #[arg(long, value_name = "X,Y,Z")]
    pub camera_dir: Option<String>,
    /// 3D: vertical field of view in degrees.
    #[arg(long, default_value_t = 40.0)]
    pub fov: f64,
    /// No summary line.
    #[arg(long)]
    pub quiet: bool,
}

/// The backend to run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BackendArg {
    /// One thread: the reference.
    Serial,
    /// All cores (or --threads).
    Rayon,
    /// wgpu on Vulkan (f32).
    Gpu,
}

/// The floating-point precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PrecisionArg {
    /// 32-bit (the GPU default).
    F32,
    /// 64-bit (the CPU default).
    F64,
}

/// A frame file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// VTK XML PolyData (`.vtp`) with a `frames.pvd` series for ParaView.
    Vtk,
    /// CSV with header `id,x,y,z,vx,vy,vz,density,pressure`, rows in id order.
    Csv,
}

impl FormatArg {
    /// The name on the command line (`vtk`, `csv`).
    pub fn name(self) -> &'static str {
        match self {
            FormatArg::Vtk => "vtk",
            FormatArg::Csv => "csv",
        }
    }

    /// The format of a [`name`](Self::name).
    pub fn from_name(name: &str) -> Option<Self> {
        [FormatArg::Vtk, FormatArg::Csv]
            .into_iter()
            .find(|f| f.name() == name)
    }
}

/// `sph run` arguments.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// A built-in scene name (see `sph scenes`) or a path to a TOML file.
    #[arg(required_unless_present = "resume")]
    pub scene: Option<String>,
    /// Go on with the run in RUN_DIR from its checkpoint (written every
    /// --checkpoint-every frames and at every ending): same scene, backend,
    /// precision and output, to the run's end, --until or --steps.
    #[arg(
        long,
        value_name = "RUN_DIR",
        conflicts_with_all = ["scene", "out", "force", "every", "format", "set"]
    )]
    pub resume: Option<PathBuf>,
    /// Backend [default: rayon; with --resume, the run's own].
    #[arg(long, value_enum)]
    pub backend: Option<BackendArg>,
    /// Precision (default f64 on the CPU, f32 on the GPU; with --resume,
    /// the run's own).
    #[arg(long, value_enum)]
    pub precision: Option<PrecisionArg>,
    /// Number of steps to take (instead of the scene's duration; with
    /// --resume, steps beyond the checkpoint).
    #[arg(long, conflicts_with = "until")]
    pub steps: Option<u64>,
    /// Simulated time to run to (instead of the scene's duration).
    #[arg(long)]
    pub until: Option<f64>,
    /// Write a checkpoint (`checkpoint.sph`, for --resume) every K frames;
    /// one is always written at the end, however the run ends.
    #[arg(long, value_name = "K", default_value_t = 10)]
    pub checkpoint_every: usize,
    /// Output directory (default: `runs/NAME`, NAME the scene's name made
    /// safe as a file name).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an earlier run in the output directory (only once the new
    /// run's solver is built; without it such a directory is refused).
    #[arg(long)]
    pub force: bool,
    /// Write a frame every K steps (default: the scene's output.every).
    #[arg(long)]
    pub every: Option<u64>,
    /// Frame formats, comma separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "vtk")]
    pub format: Vec<FormatArg>,
    /// Override a scene value: a dotted path and a TOML value, e.g.
    /// `--set physics.gravity=[0,-2]` or `--set fluid[0].spacing=0.01`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Rayon threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run even where the memory the run needs (estimated before anything
    /// is allocated) exceeds what the machine, its control group or
    /// `ulimit -v` leaves.
    #[arg(long)]
    pub skip_memory_check: bool,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
}

impl Command {
    /// Runs the subcommand.
    pub fn execute(self) -> Result<(), CliError> {
        match self {
            Command::Scenes => {
                crate::scene_source::list_scenes();
                Ok(())
            }
            Command::Run(args) => crate::run::run(&args),
            Command::Render(args) => crate::render::render(&args),
            Command::Bench(args) => crate::bench::bench(&args),
            Command::Report(args) => crate::report::report(&args),
        }
    }
}
