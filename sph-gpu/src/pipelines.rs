//! Explicit bind-group layouts (read from the composed shaders) and
//! compute pipelines, compiled once per context for each distinct shader.

use crate::shaders::BindingUse;

/// What a binding holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    /// A uniform buffer.
    Uniform,
    /// A read-only storage buffer.
    ReadOnly,
    /// A read-write storage buffer.
    Storage,
}

/// A compiled pass: its pipeline, its bind-group layout and the bindings
/// the layout has.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The pipeline.
    pub pipeline: wgpu::ComputePipeline,
    /// Its bind-group layout (group 0).
    pub layout: wgpu::BindGroupLayout,
    /// The bindings of the layout, by number.
    pub bindings: Vec<BindingUse>,
}

/// The bind-group layout for `bindings` and a compute pipeline for `entry`
/// of `module` over it.
pub fn compute_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    entry: &str,
    bindings: &[BindingUse],
) -> Compiled {
    let entries: Vec<wgpu::BindGroupLayoutEntry> = bindings
        .iter()
        .map(|b| wgpu::BindGroupLayoutEntry {
            binding: b.binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: match b.kind {
                    Binding::Uniform => wgpu::BufferBindingType::Uniform,
                    Binding::ReadOnly => wgpu::BufferBindingType::Storage { read_only: true },
                    Binding::Storage => wgpu::BufferBindingType::Storage { read_only: false },
                },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect();
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(entry),
        entries: &entries,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: Some(
            &device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(entry),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            }),
        ),
        module,
        entry_point: Some(entry),
        compilation_options: wgpu::PipelineCompilationOptions::default(),
        cache: None,
    });
    Compiled {
        pipeline,
        layout,
        bindings: bindings.to_vec(),
    }
}

/// A 2D workgroup grid covering `groups` workgroups (at most 65535 per
/// dimension): `(x, y)` with `x * y >= groups`.
pub fn dispatch_size(groups: u32) -> (u32, u32) {
    const MAX: u32 = 65535;
    if groups <= MAX {
        (groups.max(1), 1)
    } else {
        (MAX, groups.div_ceil(MAX))
    }
}
