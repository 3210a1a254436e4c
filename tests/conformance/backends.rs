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

    /// How far inside the solid a particle at `x` may lie by rounding
    /// alone: in f32, where the guard puts a particle on the wall (phi = 0
    /// in f32 arithmetic), its position and the wall's distance carry a few
    /// units in the last place of the coordinates, `8 eps (1 + max |x_k|)`
    /// (1.9e-6 m at 1 m, 1.6e-5 m at 15 m); 0 in f64.
    pub fn position_tolerance(&self, x: &[f64]) -> f64 {
        position_tolerance(self.builder.precision, x)
    }
}

/// [`Subject::position_tolerance`] for `precision`.
pub fn position_tolerance(precision: Precision, x: &[f64]) -> f64 {
    match precision {
        Precision::F32 => {
            let scale = x.iter().fold(0.0f64, |m, c| m.max(c.abs()));
            8.0 * f64::from(f32::EPSILON) * (1.0 + scale)
        }
        Precision::F64 => 0.0,
    }
}

/// The device, opened once for the whole suite; `None` (with one notice)
/// where there is no Vulkan adapter, a failure where `SPH_REQUIRE_GPU` is
/// set (as in CI; see `sph_test_support::gpu`).
fn gpu() -> Option<Arc<GpuContext>> {
    static CTX: OnceLock<Option<Arc<GpuContext>>> = OnceLock::new();
    CTX.get_or_init(|| {
        sph_test_support::gpu::or_skip(
            GpuContext::new().map(Arc::new),
            "the conformance suite's GPU subject",
        )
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

/// The GPU (f32), where present.
pub fn gpu_subject() -> Option<Subject> {
    subject(Backend::Gpu, Precision::F32)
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

/// What validation says of scene `text`: its problems, or empty for a
/// valid scene.
pub fn problems(text: &str) -> String {
    Scene::from_toml_str(text)
        .map(|_| String::new())
        .unwrap_or_else(|e| e.to_string())
}
