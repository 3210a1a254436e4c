//! The GPU context: instance, adapter, device and queue, built once.

use crate::pipelines::{Compiled, compute_pipeline};
use crate::shaders::bindings_of;
use sph_core::SolverError;
use std::collections::HashMap;
use std::sync::Mutex;

/// A wgpu device on the Vulkan backend, with the adapter it came from.
/// Built once and shared by every pipeline; tests may build their own from
/// a device and queue they already hold ([`GpuContext::from_parts`]).
///
/// It keeps the pipelines it has compiled, by their composed shader: two
/// solvers whose scenes make the same choices (a resized scene, another
/// rest density) share them.
#[derive(Debug)]
pub struct GpuContext {
    /// The logical device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter says about itself (name, driver, type).
    pub info: wgpu::AdapterInfo,
    pipelines: Mutex<PipelineCache>,
}

/// Compiled pipelines by the text of their composed shader and entry.
#[derive(Debug, Default)]
struct PipelineCache {
    compiled: HashMap<(String, String), Compiled>,
    misses: u64,
}

impl GpuContext {
    /// Opens the first Vulkan adapter (a discrete GPU if there is one) with
    /// its own limits. Only Vulkan is asked for, so a missing driver is an
    /// error that says so, never a silent fall-back to a slow GL path.
    pub fn new() -> Result<Self, SolverError> {
        Self::with_limits(None)
    }

    /// As [`new`](Self::new), with `limits` instead of the adapter's own
    /// (lower ones, to test how the solver meets small devices).
    pub fn with_limits(limits: Option<wgpu::Limits>) -> Result<Self, SolverError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::VULKAN,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| SolverError::Device(no_adapter_message(&e.to_string())))?;
        let info = adapter.get_info();
        let limits = limits.unwrap_or_else(|| adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("sph"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            ..Default::default()
        }))
        .map_err(|e| {
            SolverError::Device(format!(
                "the Vulkan adapter `{}` refused a device: {e}",
                info.name
            ))
        })?;
        Ok(Self::from_parts(device, queue, info))
    }

    /// A context over a device and queue the caller already holds.
    #[must_use]
    pub fn from_parts(device: wgpu::Device, queue: wgpu::Queue, info: wgpu::AdapterInfo) -> Self {
        Self {
            device,
            queue,
            info,
            pipelines: Mutex::new(PipelineCache::default()),
        }
    }

    /// The pipeline of entry `entry` of the composed, validated `module`
    /// (named `label`), compiled on first use and kept; its bind-group
    /// layout is read from the module's own bindings.
    pub fn pipeline(
        &self,
        label: &str,
        module: &naga::Module,
        entry: &str,
    ) -> Result<Compiled, SolverError> {
        // The module's WGSL is its identity: equal text, equal pipeline.
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(module)
        .map_err(|e| SolverError::Device(format!("shader {label} does not validate: {e:?}")))?;
        let text = naga::back::wgsl::write_string(
            module,
            &info,
            naga::back::wgsl::WriterFlags::empty(),
        )
        .map_err(|e| SolverError::Device(format!("shader {label} cannot be written: {e}")))?;
        let key = (text, entry.to_owned());
        let mut cache = self.pipelines.lock().map_err(|_| {
            SolverError::Device("the pipeline cache was poisoned by a panic".into())
        })?;
        if let Some(c) = cache.compiled.get(&key) {
            return Ok(c.clone());
        }
        let bindings =
            bindings_of(module, entry, label).map_err(|e| SolverError::Device(e.to_string()))?;
        let shader = self
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module.clone())),
            });
        let compiled = compute_pipeline(&self.device, &shader, entry, &bindings);
        cache.misses += 1;
        cache.compiled.insert(key, compiled.clone());
        Ok(compiled)
    }

    /// How many pipelines this context has compiled (each distinct shader
    /// once, however many solvers use it).
    #[must_use]
    pub fn pipelines_compiled(&self) -> u64 {
        self.pipelines.lock().map_or(0, |c| c.misses)
    }

    /// `name (driver, device type)`, for reports.
    #[must_use]
    pub fn describe(&self) -> String {
        format!(
            "{} ({} {}, {:?})",
            self.info.name, self.info.driver, self.info.driver_info, self.info.device_type
        )
    }
}

/// What to tell a user who has no Vulkan adapter: which adapters exist on
/// other backends (a GL-only machine), and how to get one.
fn no_adapter_message(cause: &str) -> String {
    let all = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::all(),
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let others: Vec<String> = pollster::block_on(all.enumerate_adapters(wgpu::Backends::all()))
        .iter()
        .map(|a| {
            let i = a.get_info();
            format!("{} on {:?}", i.name, i.backend)
        })
        .collect();
    no_adapter_text(cause, &others)
}

/// The message of [`no_adapter_message`] for the adapters `others` found on
/// other backends.
fn no_adapter_text(cause: &str, others: &[String]) -> String {
    let found = if others.is_empty() {
        "no adapter on any backend".to_owned()
    } else {
        format!("only non-Vulkan adapters: {}", others.join(", "))
    };
    format!(
        "no Vulkan adapter ({cause}; {found}). The GPU backend runs on Vulkan only; install a Vulkan \
         driver, or Mesa's software one (Debian: apt-get install mesa-vulkan-drivers libvulkan1)"
    )
}

#[cfg(test)]
mod tests {
    use super::no_adapter_text;

    #[test]
    fn a_gl_only_machine_is_told_what_it_has_and_what_to_install() {
        let m = no_adapter_text("no adapter found", &["llvmpipe on Gl".to_owned()]);
        assert!(
            m.contains("only non-Vulkan adapters: llvmpipe on Gl"),
            "{m}"
        );
        assert!(
            m.contains("Vulkan only") && m.contains("mesa-vulkan-drivers"),
            "{m}"
        );
        let none = no_adapter_text("no adapter found", &[]);
        assert!(none.contains("no adapter on any backend"), "{none}");
    }
}
