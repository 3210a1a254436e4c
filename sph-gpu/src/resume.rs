//! Saving and restoring the device state between two steps, for
//! checkpoints: the particle buffers in slot order and the host's
//! bookkeeping. The grid, lists and scratch are rebuilt by the next step.

use crate::gpu_solver::GpuSolver;
use crate::readback;
use nalgebra::SVector;
use sph_core::{ParameterError, Real, SolverError, SolverState};

impl<const D: usize> GpuSolver<D> {
    /// The state in slot order (a readback of the particle buffers).
    pub(crate) fn save(&self) -> Result<SolverState<D>, SolverError> {
        let n = u64::from(self.n);
        let c = self.parity;
        let scalars = |buf: &wgpu::Buffer| -> Result<Vec<f64>, SolverError> {
            Ok(readback::read::<f32>(&self.ctx, buf, n * 4)?
                .into_iter()
                .map(f64::from)
                .collect())
        };
        let velocities: Vec<[f32; 4]> = readback::read(&self.ctx, &self.bufs.vel[c], n * 16)?;
        // The continuity equation's density is state in the velocities' w.
        let densities = if self.model.density.continuity.is_some() {
            velocities.iter().map(|v| f64::from(v[3])).collect()
        } else {
            scalars(&self.bufs.rho)?
        };
        let fields = self.model.scheme.carried_fields() as u64;
        let carried = if fields == 0 {
            Vec::new()
        } else {
            readback::read::<f32>(&self.ctx, &self.bufs.carried, fields * n * 4)?
                .into_iter()
                .map(f64::from)
                .collect()
        };
        Ok(SolverState {
            time: self.time,
            stats: self.stats,
            ids: readback::read::<u32>(&self.ctx, &self.bufs.ids, n * 4)?,
            positions: self.read_vec(&self.bufs.pos[c])?,
            velocities: velocities
                .iter()
                .map(|v| SVector::from_fn(|k, _| f64::from(v[k])))
                .collect(),
            masses: scalars(&self.bufs.mass)?,
            densities,
            pressures: scalars(&self.bufs.prs)?,
            carried,
        })
    }

    /// Writes `state` into the current parity's buffers, after checking
    /// that it fits and that every value is an `f32`.
    pub(crate) fn restore(&mut self, state: &SolverState<D>) -> Result<(), SolverError> {
        state.check(self.n as usize, self.model.scheme.carried_fields())?;
        let values = state.values_in::<f32>()?;
        let speed = f32::exactly(state.stats.max_speed).ok_or_else(|| {
            ParameterError::plain("state", "its largest speed is not an f32 number: it was saved by a solver of another precision")
        })?;
        let vec4 = |v: &[SVector<f32, D>], w: &[f32]| -> Vec<[f32; 4]> {
            v.iter()
                .zip(w)
                .map(|(x, &w)| {
                    let mut out = [0.0; 4];
                    out[..D].copy_from_slice(x.as_slice());
                    out[3] = w;
                    out
                })
                .collect()
        };
        let zeros = vec![0.0; state.len()];
        let continuity = self.model.density.continuity.is_some();
        let pos = vec4(&values.positions, &zeros);
        let w = if continuity {
            &values.densities
        } else {
            &zeros
        };
        let vel = vec4(&values.velocities, w);
        let q = &self.ctx.queue;
        let c = self.parity;
        q.write_buffer(&self.bufs.pos[c], 0, bytemuck::cast_slice(&pos));
        q.write_buffer(&self.bufs.vel[c], 0, bytemuck::cast_slice(&vel));
        q.write_buffer(&self.bufs.mass, 0, bytemuck::cast_slice(&values.masses));
        q.write_buffer(&self.bufs.ids, 0, bytemuck::cast_slice(&state.ids));
        q.write_buffer(&self.bufs.rho, 0, bytemuck::cast_slice(&values.densities));
        q.write_buffer(&self.bufs.prs, 0, bytemuck::cast_slice(&values.pressures));
        if self.model.scheme.carried_fields() > 0 {
            q.write_buffer(&self.bufs.carried, 0, bytemuck::cast_slice(&values.carried));
        }
        q.submit([]);
        self.time = state.time;
        self.stats = state.stats;
        self.speed_bits = speed.to_bits();
        Ok(())
    }
}
