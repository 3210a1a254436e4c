//! Choosing a backend and a precision, and building a solver from a scene.

use sph_core::scene::Scene;
use sph_core::{ParameterError, Solver, SolverError};
use sph_cpu::{CpuSolver, Rayon, Serial};
use std::any::Any;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

/// Which backend runs the simulation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Backend {
    /// One thread, the reference.
    Serial,
    /// A rayon pool (see [`SolverBuilder::threads`]).
    #[default]
    Rayon,
    /// wgpu on Vulkan, f32.
    Gpu,
}

impl Backend {
    /// `"serial"`, `"rayon"` or `"gpu"`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Backend::Serial => "serial",
            Backend::Rayon => "rayon",
            Backend::Gpu => "gpu",
        }
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Backend {
    type Err = ParameterError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "serial" => Ok(Backend::Serial),
            "rayon" => Ok(Backend::Rayon),
            "gpu" => Ok(Backend::Gpu),
            _ => Err(ParameterError::plain(
                "backend",
                &format!("unknown backend `{s}`; expected serial, rayon or gpu"),
            )),
        }
    }
}

/// The floating-point precision of the simulation state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// 32-bit.
    F32,
    /// 64-bit (the CPU default).
    #[default]
    F64,
}

impl FromStr for Precision {
    type Err = ParameterError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "f32" => Ok(Precision::F32),
            "f64" => Ok(Precision::F64),
            _ => Err(ParameterError::plain(
                "precision",
                &format!("unknown precision `{s}`; expected f32 or f64"),
            )),
        }
    }
}

/// A solver of either dimension.
pub enum AnySolver {
    /// A 2D solver.
    D2(Box<dyn Solver<2>>),
    /// A 3D solver.
    D3(Box<dyn Solver<3>>),
}

impl fmt::Debug for AnySolver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnySolver::D2(s) => write!(f, "AnySolver::D2({}, {} particles)", s.backend(), s.len()),
            AnySolver::D3(s) => write!(f, "AnySolver::D3({}, {} particles)", s.backend(), s.len()),
        }
    }
}

/// How to build a solver: backend, precision and thread count.
///
/// # Example
/// ```
/// use sph::{Backend, Precision, SolverBuilder};
/// use sph::core::scene::Scene;
/// let scene = Scene::from_toml_str(sph::scenes::builtin("seed-1").unwrap()).unwrap();
/// let mut solver = SolverBuilder::new(Backend::Serial, Precision::F64).build::<2>(&scene).unwrap();
/// solver.step().unwrap();
/// assert_eq!(solver.len(), 100);
/// let Err(err) = SolverBuilder::new(Backend::Gpu, Precision::F64).build::<2>(&scene) else {
///     panic!("the GPU computes in f32");
/// };
/// assert!(err.to_string().contains("f32"));
/// ```
#[derive(Clone, Debug, Default)]
pub struct SolverBuilder {
    /// The backend.
    pub backend: Backend,
    /// The precision.
    pub precision: Precision,
    /// Rayon threads (`None`: one per core); must be `None` or 1 for serial.
    pub threads: Option<usize>,
    /// How the GPU backend finds neighbours (ignored by the CPU backends).
    pub gpu_neighbours: sph_gpu::NeighbourMode,
    /// The device the GPU backend runs on (`None`: each build opens its
    /// own). Solvers sharing a context share its compiled pipelines.
    pub gpu_context: Option<Arc<sph_gpu::GpuContext>>,
}

impl SolverBuilder {
    /// A builder for `backend` in `precision`, default threads.
    #[must_use]
    pub fn new(backend: Backend, precision: Precision) -> Self {
        Self {
            backend,
            precision,
            threads: None,
            gpu_neighbours: sph_gpu::NeighbourMode::default(),
            gpu_context: None,
        }
    }

    /// With the GPU backend on `ctx` (shared, with its compiled pipelines,
    /// by every solver built with it).
    #[must_use]
    pub fn gpu_context(self, ctx: Arc<sph_gpu::GpuContext>) -> Self {
        Self {
            gpu_context: Some(ctx),
            ..self
        }
    }

    /// With the GPU backend finding neighbours by `mode`.
    #[must_use]
    pub fn gpu_neighbours(self, mode: sph_gpu::NeighbourMode) -> Self {
        Self {
            gpu_neighbours: mode,
            ..self
        }
    }

    /// With `threads` rayon threads.
    #[must_use]
    pub fn threads(self, threads: usize) -> Self {
        Self {
            threads: Some(threads),
            ..self
        }
    }

    /// Builds a solver for a `D`-dimensional scene.
    ///
    /// The solvers of each dimension are built by one non-generic function
    /// of this crate ([`Self::build_2d`], [`Self::build_3d`]), so that a
    /// crate calling `build::<D>` does not compile every backend's solver
    /// again for itself (generic code is compiled where it is used: eight
    /// CPU solvers and the GPU's per dimension were half of each test
    /// binary's build).
    pub fn build<const D: usize>(&self, scene: &Scene) -> Result<Box<dyn Solver<D>>, SolverError> {
        sph_core::constants::assert_dimension::<D>();
        let built: Box<dyn Any> = match D {
            2 => Box::new(self.build_2d(scene)?),
            _ => Box::new(self.build_3d(scene)?),
        };
        match built.downcast::<Box<dyn Solver<D>>>() {
            Ok(solver) => Ok(*solver),
            Err(_) => unreachable!("a solver of dimension {D} is a Box<dyn Solver<{D}>>"),
        }
    }

    /// Builds a solver for a two-dimensional scene.
    pub fn build_2d(&self, scene: &Scene) -> Result<Box<dyn Solver<2>>, SolverError> {
        self.build_in::<2>(scene)
    }

    /// Builds a solver for a three-dimensional scene.
    pub fn build_3d(&self, scene: &Scene) -> Result<Box<dyn Solver<3>>, SolverError> {
        self.build_in::<3>(scene)
    }

    /// The backends' solvers of dimension `D`: instantiated here only,
    /// through [`Self::build_2d`] and [`Self::build_3d`].
    fn build_in<const D: usize>(&self, scene: &Scene) -> Result<Box<dyn Solver<D>>, SolverError> {
        match (self.backend, self.precision) {
            (Backend::Serial, _) if self.threads.is_some_and(|t| t != 1) => {
                Err(ParameterError::plain(
                    "threads",
                    "the serial backend runs on one thread; use --backend rayon for more",
                )
                .into())
            }
            (Backend::Serial, Precision::F32) => {
                Ok(Box::new(CpuSolver::<f32, D, _>::new(scene, Serial)?))
            }
            (Backend::Serial, Precision::F64) => {
                Ok(Box::new(CpuSolver::<f64, D, _>::new(scene, Serial)?))
            }
            (Backend::Rayon, Precision::F32) => {
                Ok(Box::new(CpuSolver::<f32, D, _>::new(scene, self.rayon()?)?))
            }
            (Backend::Rayon, Precision::F64) => {
                Ok(Box::new(CpuSolver::<f64, D, _>::new(scene, self.rayon()?)?))
            }
            (Backend::Gpu, Precision::F64) => Err(ParameterError::plain(
                "precision",
                "the gpu backend computes in f32; ask for f32, or use the serial or rayon backend for f64",
            )
            .into()),
            (Backend::Gpu, Precision::F32) => {
                let ctx = match &self.gpu_context {
                    Some(ctx) => Arc::clone(ctx),
                    None => Arc::new(sph_gpu::GpuContext::new()?),
                };
                Ok(Box::new(sph_gpu::GpuSolver::<D>::with_mode(
                    scene,
                    ctx,
                    self.gpu_neighbours,
                )?))
            }
        }
    }

    /// Builds a solver for a scene of either dimension.
    pub fn build_any(&self, scene: &Scene) -> Result<AnySolver, SolverError> {
        match scene.dimension {
            2 => Ok(AnySolver::D2(self.build_2d(scene)?)),
            3 => Ok(AnySolver::D3(self.build_3d(scene)?)),
            d => {
                Err(ParameterError::plain("dimension", &format!("must be 2 or 3, got {d}")).into())
            }
        }
    }

    fn rayon(&self) -> Result<Rayon, SolverError> {
        match self.threads {
            Some(t) => Rayon::with_threads(t),
            None => Ok(Rayon::global()),
        }
    }
}
