//! Evaluating the generated SDF on the device, for conformance tests and
//! debugging: the same `sph::geometry` module the solver's shaders import,
//! called by `shaders/tools/sdf_eval.wgsl`.

use crate::context::GpuContext;
use crate::shaders::{ShaderDefs, ShaderLibrary};
use crate::{WORKGROUP_SIZE, readback};
use sph_core::SolverError;
use sph_core::geometry::SdfSpec;
use wgpu::util::DeviceExt;

/// The evaluation shader.
const SOURCE: (&str, &str) = (
    "tools/sdf_eval.wgsl",
    include_str!("../shaders/tools/sdf_eval.wgsl"),
);

/// `(phi, grad)` of the generated SDF of `spec` at each point, computed on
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
    let device_error = |e: crate::shaders::ShaderError| SolverError::Device(e.to_string());
    let mut library = ShaderLibrary::new::<D>(spec).map_err(device_error)?;
    let module = library
        .compose_source(SOURCE.0, SOURCE.1, &ShaderDefs::base::<D>())
        .map_err(device_error)?;
    let compiled = ctx.pipeline(SOURCE.0, &module, "main")?;
    let device = &ctx.device;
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
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("sdf_eval"),
        layout: &compiled.layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 30,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 31,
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
        pass.set_pipeline(&compiled.pipeline);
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
