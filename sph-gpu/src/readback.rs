//! The one way data comes back from the device.

use crate::context::GpuContext;
use sph_core::SolverError;

/// Copies `bytes` from the start of `buffer` (which needs `COPY_SRC`) into
/// host memory as `T`s, waiting for the device.
pub fn read<T: bytemuck::Pod>(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    bytes: u64,
) -> Result<Vec<T>, SolverError> {
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback staging"),
        size: bytes,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut enc = ctx
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
    enc.copy_buffer_to_buffer(buffer, 0, &staging, 0, bytes);
    ctx.queue.submit([enc.finish()]);
    let slice = staging.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| SolverError::Device(format!("waiting for the device failed: {e}")))?;
    rx.recv()
        .map_err(|e| SolverError::Device(format!("readback was never answered: {e}")))?
        .map_err(|e| SolverError::Device(format!("cannot map the readback buffer: {e}")))?;
    let view = slice
        .get_mapped_range()
        .map_err(|e| SolverError::Device(format!("cannot read the mapped buffer: {e}")))?;
    let out = bytemuck::cast_slice::<u8, T>(&view).to_vec();
    drop(view);
    staging.unmap();
    Ok(out)
}
