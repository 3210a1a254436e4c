//! The scene's probes sampled on the device ([`sph_core::probes`]):
//! `shaders/probes/sample.wgsl` computes each point's sums over a grid of
//! the current positions, and only those sums (8 bytes a point) are read
//! back.

use crate::context::GpuContext;
use crate::gpu_solver::GpuSolver;
use crate::passes::NeighbourMode;
use crate::pipelines::Compiled;
use crate::shaders::{ShaderDefs, ShaderLibrary};
use crate::{WORKGROUP_SIZE, readback};
use sph_core::SolverError;
use sph_core::model::Model;
use sph_core::probes::PointSums;
use wgpu::util::DeviceExt;

/// The sampling shader.
const SOURCE: (&str, &str) = (
    "probes/sample.wgsl",
    include_str!("../shaders/probes/sample.wgsl"),
);

/// The probe points' buffers and the sampling pipeline.
#[derive(Debug)]
pub(crate) struct GpuProbes {
    compiled: Compiled,
    points: wgpu::Buffer,
    sums: wgpu::Buffer,
    count: u32,
}

/// The binding of the points (the shader's own).
const POINTS: u32 = 32;
/// The binding of the sums.
const SUMS: u32 = 33;

impl GpuProbes {
    /// The pipeline and buffers for `model`'s probe points; `None` for a
    /// model without probes.
    pub(crate) fn new<const D: usize>(
        ctx: &GpuContext,
        library: &mut ShaderLibrary,
        model: &Model<f32, D>,
        mode: NeighbourMode,
    ) -> Result<Option<Self>, SolverError> {
        let points = model.probes.points();
        if points.is_empty() {
            return Ok(None);
        }
        let module = library
            .compose_source(SOURCE.0, SOURCE.1, &ShaderDefs::for_model(model, mode))
            .map_err(|e| SolverError::Device(e.to_string()))?;
        let compiled = ctx.pipeline(SOURCE.0, &module, "main")?;
        let padded: Vec<[f32; 4]> = points
            .iter()
            .map(|p| std::array::from_fn(|k| if k < D { p[k] as f32 } else { 0.0 }))
            .collect();
        let device = &ctx.device;
        let points_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("probe points"),
            contents: bytemuck::cast_slice(&padded),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let sums = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("probe sums"),
            size: (points.len() * 8) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Ok(Some(Self {
            compiled,
            points: points_buf,
            sums,
            count: points.len() as u32,
        }))
    }
}

impl<const D: usize> GpuSolver<D> {
    /// The sums at every probe point in the current state: the grid of the
    /// current positions (hash, scan, scatter; the next step builds its own),
    /// then the sampling pass, in one submission with one readback of the
    /// sums.
    pub(crate) fn probe_sums(&self) -> Result<Vec<PointSums>, SolverError> {
        let Some(probes) = &self.probes else {
            return Ok(Vec::new());
        };
        let c = self.parity;
        let entries: Vec<wgpu::BindGroupEntry<'_>> = probes
            .compiled
            .bindings
            .iter()
            .filter_map(|b| {
                let buf = match b.binding {
                    POINTS => Some(&probes.points),
                    SUMS => Some(&probes.sums),
                    other => self.bufs.at(other, c),
                };
                buf.map(|buf| wgpu::BindGroupEntry {
                    binding: b.binding,
                    resource: buf.as_entire_binding(),
                })
            })
            .collect();
        let bind = self
            .ctx
            .device
            .create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(SOURCE.0),
                layout: &probes.compiled.layout,
                entries: &entries,
            });
        // The grid passes skip a halted state: start from clear status words.
        self.clear_status();
        let mut enc = self.encoder();
        enc.clear_buffer(&self.bufs.counts, 0, None);
        enc.clear_buffer(&self.bufs.cursor, 0, None);
        {
            let mut cpass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("probes"),
                timestamp_writes: None,
            });
            self.record_grid(&mut cpass, c);
            cpass.set_pipeline(&probes.compiled.pipeline);
            cpass.set_bind_group(0, &bind, &[]);
            cpass.dispatch_workgroups(probes.count.div_ceil(WORKGROUP_SIZE), 1, 1);
        }
        self.ctx.queue.submit([enc.finish()]);
        let raw: Vec<[f32; 2]> =
            readback::read(&self.ctx, &probes.sums, u64::from(probes.count) * 8)?;
        Ok(raw
            .into_iter()
            .map(|[volume, pressure]| PointSums {
                volume: f64::from(volume),
                pressure: f64::from(pressure),
            })
            .collect())
    }
}
