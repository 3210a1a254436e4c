//! The backends the suite runs on, and what each computes in.

use sph::core::scene::Scene;
use sph::gpu::GpuContext;
use sph::{Backend, Precision, SolverBuilder};
use std::sync::{Arc, OnceLock};

/// One backend in one precision.
#[derive(Clone, Debug)]
pub struct Subject {
    /// How to build its solvers.
    pub builder: SolverBuilder,
    /// `serial f64`, `rayon f32`, `gpu f32`.
    pub label: String,
}

impl Subject {
    /// The precision's unit round-off relative to f64's: tolerances that
    /// are round-off in f64 scale by it.
    pub fn epsilon_ratio(&self) -> f64 {
        match self.builder.precision {
            Precision::F32 => f64::from(f32::EPSILON) / f64::EPSILON,
            Precision::F64 => 1.0,
        }
    }

    /// The resolution of the precision's positions near a wall 1 m away:
    /// an f32 particle may sit 1e-6 m inside the solid by rounding alone.
    pub fn position_tolerance(&self) -> f64 {
        match self.builder.precision {
            Precision::F32 => 1e-6,
            Precision::F64 => 0.0,
        }
    }
}

/// The device, opened once for the whole suite; `None` (with a notice)
/// where there is no Vulkan adapter.
fn gpu() -> Option<Arc<GpuContext>> {
    static CTX: OnceLock<Option<Arc<GpuContext>>> = OnceLock::new();
    CTX.get_or_init(|| match GpuContext::new() {
        Ok(ctx) => Some(Arc::new(ctx)),
        Err(e) => {
            eprintln!("conformance: the GPU is left out: {e}");
            None
        }
    })
    .clone()
}

fn subject(backend: Backend, precision: Precision) -> Option<Subject> {
    let label = format!(
        "{} {}",
        backend.name(),
        match precision {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    );
    let builder = SolverBuilder::new(backend, precision);
    let builder = if backend == Backend::Gpu {
        builder.gpu_context(gpu()?)
    } else {
        builder
    };
    Some(Subject { builder, label })
}

/// Serial f64 (the reference), rayon f32 and the GPU (f32, where present).
pub fn all() -> Vec<Subject> {
    [
        (Backend::Serial, Precision::F64),
        (Backend::Rayon, Precision::F32),
        (Backend::Gpu, Precision::F32),
    ]
    .into_iter()
    .filter_map(|(b, p)| subject(b, p))
    .collect()
}

/// Every backend in f32, and the CPU in f64 too.
pub fn every_precision() -> Vec<Subject> {
    [
        (Backend::Serial, Precision::F64),
        (Backend::Serial, Precision::F32),
        (Backend::Rayon, Precision::F64),
        (Backend::Rayon, Precision::F32),
        (Backend::Gpu, Precision::F32),
    ]
    .into_iter()
    .filter_map(|(b, p)| subject(b, p))
    .collect()
}

/// A built-in scene.
pub fn builtin(name: &str) -> Scene {
    Scene::from_toml_str(sph::scenes::builtin(name).unwrap()).unwrap()
}
