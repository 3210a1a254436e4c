//! Exclusive prefix sum of a `u32` buffer on the device, multi-level, so
//! that it scales to any length the device can hold: each level scans
//! blocks of `WORKGROUP_SIZE` in shared memory and writes one sum per block;
//! the block sums are scanned the same way, and added back down.

use crate::WORKGROUP_SIZE;
use crate::context::GpuContext;
use crate::layout::ScanParams;
use crate::pipelines::dispatch_size;
use crate::shaders::{ShaderDefs, ShaderLibrary};
use sph_core::SolverError;
use wgpu::util::DeviceExt;

/// The scan's shader file.
const SOURCE: (&str, &str) = ("grid/scan.wgsl", include_str!("../shaders/grid/scan.wgsl"));

/// One level: the data it scans and its block sums.
struct Level {
    len: u32,
    groups: (u32, u32),
    bind: wgpu::BindGroup,
}

/// A prepared scan of a buffer of fixed length.
pub struct Scan {
    scan: wgpu::ComputePipeline,
    add: wgpu::ComputePipeline,
    levels: Vec<Level>,
    _buffers: Vec<wgpu::Buffer>,
}

impl std::fmt::Debug for Scan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Scan({} levels)", self.levels.len())
    }
}

impl Scan {
    /// Prepares the exclusive scan of the first `len` `u32`s of `data`.
    pub fn new(
        ctx: &GpuContext,
        library: &mut ShaderLibrary,
        data: &wgpu::Buffer,
        len: u32,
    ) -> Result<Self, SolverError> {
        let device = &ctx.device;
        let module = library
            .compose_source(SOURCE.0, SOURCE.1, &ShaderDefs::base::<2>())
            .map_err(|e| SolverError::Device(e.to_string()))?;
        let scan = ctx.pipeline(SOURCE.0, &module, "scan_blocks")?;
        let add = ctx.pipeline(SOURCE.0, &module, "add_blocks")?.pipeline;
        let layout = scan.layout.clone();
        let scan = scan.pipeline;
        let mut levels = Vec::new();
        let mut buffers = Vec::new();
        let mut current: Option<wgpu::Buffer> = None;
        let mut n = len;
        loop {
            let blocks = n.div_ceil(WORKGROUP_SIZE).max(1);
            let sums = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("scan block sums"),
                size: u64::from(blocks.max(1)) * 4,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            });
            let groups = dispatch_size(blocks);
            let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("scan params"),
                contents: bytemuck::bytes_of(&ScanParams {
                    len: n,
                    groups_x: groups.0,
                    pad: [0; 2],
                }),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let target = current.as_ref().unwrap_or(data);
            let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("scan level"),
                layout: &layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: params.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: target.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: sums.as_entire_binding(),
                    },
                ],
            });
            levels.push(Level {
                len: n,
                groups,
                bind,
            });
            buffers.push(params);
            if let Some(b) = current.take() {
                buffers.push(b);
            }
            if blocks == 1 {
                buffers.push(sums);
                break;
            }
            current = Some(sums);
            n = blocks;
        }
        Ok(Self {
            scan,
            add,
            levels,
            _buffers: buffers,
        })
    }

    /// Records the scan into `pass`.
    pub fn record(&self, pass: &mut wgpu::ComputePass<'_>) {
        for level in &self.levels {
            pass.set_pipeline(&self.scan);
            pass.set_bind_group(0, &level.bind, &[]);
            pass.dispatch_workgroups(level.groups.0, level.groups.1, 1);
        }
        for level in self.levels.iter().rev().skip(1) {
            let _ = level.len;
            pass.set_pipeline(&self.add);
            pass.set_bind_group(0, &level.bind, &[]);
            pass.dispatch_workgroups(level.groups.0, level.groups.1, 1);
        }
    }
}
