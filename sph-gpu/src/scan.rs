//! Exclusive prefix sum of a `u32` buffer on the device, multi-level, so
//! that it scales to any length the device can hold: each level scans
//! blocks of `WORKGROUP_SIZE` in shared memory and writes one sum per block;
//! the block sums are scanned the same way, and added back down.

use crate::WORKGROUP_SIZE;
use crate::context::GpuContext;
use crate::layout::{SCAN_PARAMS_WGSL, ScanParams};
use crate::pipelines::{Binding, compute_pipeline, dispatch_size};
use wgpu::util::DeviceExt;

fn source() -> String {
    format!(
        "{SCAN_PARAMS_WGSL}
@group(0) @binding(0) var<uniform> sp: ScanParams;
@group(0) @binding(1) var<storage, read_write> data: array<u32>;
@group(0) @binding(2) var<storage, read_write> sums: array<u32>;
var<workgroup> tile: array<u32, {WG}>;

@compute @workgroup_size({WG})
fn scan_blocks(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {{
  let block = wid.x + wid.y * sp.groups_x;
  let i = block * {WG}u + lid.x;
  var v = 0u;
  if (i < sp.len) {{ v = data[i]; }}
  tile[lid.x] = v;
  workgroupBarrier();
  for (var off = 1u; off < {WG}u; off = off * 2u) {{
    var t = 0u;
    if (lid.x >= off) {{ t = tile[lid.x - off]; }}
    workgroupBarrier();
    tile[lid.x] = tile[lid.x] + t;
    workgroupBarrier();
  }}
  if (i < sp.len) {{ data[i] = tile[lid.x] - v; }}
  if (lid.x == {WG}u - 1u) {{ sums[block] = tile[lid.x]; }}
}}

@compute @workgroup_size({WG})
fn add_blocks(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {{
  let block = wid.x + wid.y * sp.groups_x;
  let i = block * {WG}u + lid.x;
  if (i < sp.len) {{ data[i] = data[i] + sums[block]; }}
}}
",
        WG = WORKGROUP_SIZE
    )
}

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
    pub fn new(ctx: &GpuContext, data: &wgpu::Buffer, len: u32) -> Self {
        let device = &ctx.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scan"),
            source: wgpu::ShaderSource::Wgsl(source().into()),
        });
        let bindings = [Binding::Uniform, Binding::Storage, Binding::Storage];
        let (scan, layout) = compute_pipeline(device, &module, "scan_blocks", &bindings);
        let (add, _) = compute_pipeline(device, &module, "add_blocks", &bindings);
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
        Self {
            scan,
            add,
            levels,
            _buffers: buffers,
        }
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
