//! Evaluating the emitted SDF on the device, for conformance tests and
//! debugging: the same WGSL the solver's shaders include.

use crate::context::GpuContext;
use crate::sdf_wgsl;
use crate::{WORKGROUP_SIZE, readback};
use sph_core::SolverError;
use sph_core::geometry::SdfSpec;
use wgpu::util::DeviceExt;

/// `(phi, grad)` of the emitted SDF of `spec` at each point, computed on
/// the device in f32.
pub fn evaluate<const D: usize>(
    ctx: &GpuContext,
    spec: &SdfSpec,
    points: &[[f32; D]],
) -> Result<Vec<(f32, [f32; D])>, SolverError> {
    let n = points.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let source = format!(
        "{sdf}\n@group(0) @binding(0) var<storage, read> pts: array<vec4<f32>>;\n\
         @group(0) @binding(1) var<storage, read_write> res: array<vec4<f32>>;\n\
         @compute @workgroup_size({WORKGROUP_SIZE})\n\
         fn main(@builtin(global_invocation_id) id: vec3<u32>) {{\n\
         \x20 let i = id.x;\n  if (i >= arrayLength(&pts)) {{ return; }}\n\
         \x20 let q = pts[i];\n  let e = sdf(vec{D}<f32>({args}));\n\
         \x20 var o = vec4<f32>(0.0);\n  for (var k = 0u; k < {D}u; k++) {{ o[k] = e.grad[k]; }}\n  o.w = e.phi;\n  res[i] = o;\n}}\n",
        sdf = sdf_wgsl::emit::<D>(spec),
        args = if D == 2 { "q.x, q.y" } else { "q.x, q.y, q.z" },
    );
    let device = &ctx.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("sdf_eval"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let padded: Vec<[f32; 4]> = points
        .iter()
        .map(|p| std::array::from_fn(|k| if k < D { p[k] } else { 0.0 }))
        .collect();
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("sdf_eval points"),
        contents: bytemuck::cast_slice(&padded),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let bytes = (n * 16) as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("sdf_eval results"),
        size: bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("sdf_eval layout"),
        entries: &[storage_entry(0, true), storage_entry(1, false)],
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("sdf_eval"),
        layout: Some(
            &device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("sdf_eval"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            }),
        ),
        module: &module,
        entry_point: Some("main"),
        compilation_options: wgpu::PipelineCompilationOptions::default(),
        cache: None,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("sdf_eval"),
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: output.as_entire_binding(),
            },
        ],
    });
    let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("sdf_eval"),
    });
    {
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("sdf_eval"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups((n as u32).div_ceil(WORKGROUP_SIZE), 1, 1);
    }
    ctx.queue.submit([enc.finish()]);
    let raw: Vec<[f32; 4]> = readback::read(ctx, &output, bytes)?;
    Ok(raw
        .into_iter()
        .map(|o| (o[3], std::array::from_fn(|k| o[k])))
        .collect())
}

/// A storage-buffer entry visible to compute shaders.
pub fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}
