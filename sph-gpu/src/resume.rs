//! Saving and restoring the device state between two steps, for
//! checkpoints: the particle buffers in slot order and the host's
//! bookkeeping. The grid, lists and scratch are rebuilt by the next step.

use crate::gpu_solver::GpuSolver;
use crate::readback;
use nalgebra::SVector;
use sph_core::model::SchemeKind;
use sph_core::{ParameterError, SolverError, SolverState};

/// `x` as an `f32`, where it is one.
fn exact(x: f64) -> Option<f32> {
    let t = x as f32;
    (f64::from(t).to_bits() == x.to_bits()).then_some(t)
}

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
        let carried = match self.model.scheme {
            SchemeKind::Relaxation { .. } => scalars(&self.bufs.carried)?,
            SchemeKind::Wcsph => Vec::new(),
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
        let carries = matches!(self.model.scheme, SchemeKind::Relaxation { .. });
        state.check(self.n as usize, carries)?;
        let not_exact = || {
            SolverError::Parameter(ParameterError::plain(
                "state",
                "holds values that are not f32 numbers: it was saved by an f64 solver",
            ))
        };
        let scalars = |v: &[f64]| v.iter().map(|&x| exact(x)).collect::<Option<Vec<f32>>>();
        let vec4 = |v: &[SVector<f64, D>], w: &[f64]| -> Option<Vec<[f32; 4]>> {
            v.iter()
                .zip(w)
                .map(|(x, &w)| {
                    let mut out = [0.0; 4];
                    for k in 0..D {
                        out[k] = exact(x[k])?;
                    }
                    out[3] = exact(w)?;
                    Some(out)
                })
                .collect()
        };
        let zeros = vec![0.0; state.len()];
        let continuity = self.model.density.continuity.is_some();
        let pos = vec4(&state.positions, &zeros).ok_or_else(not_exact)?;
        let w = if continuity { &state.densities } else { &zeros };
        let vel = vec4(&state.velocities, w).ok_or_else(not_exact)?;
        let mass = scalars(&state.masses).ok_or_else(not_exact)?;
        let rho = scalars(&state.densities).ok_or_else(not_exact)?;
        let prs = scalars(&state.pressures).ok_or_else(not_exact)?;
        let carried = scalars(&state.carried).ok_or_else(not_exact)?;
        let speed = exact(state.stats.max_speed).ok_or_else(not_exact)?;
        let q = &self.ctx.queue;
        let c = self.parity;
        q.write_buffer(&self.bufs.pos[c], 0, bytemuck::cast_slice(&pos));
        q.write_buffer(&self.bufs.vel[c], 0, bytemuck::cast_slice(&vel));
        q.write_buffer(&self.bufs.mass, 0, bytemuck::cast_slice(&mass));
        q.write_buffer(&self.bufs.ids, 0, bytemuck::cast_slice(&state.ids));
        q.write_buffer(&self.bufs.rho, 0, bytemuck::cast_slice(&rho));
        q.write_buffer(&self.bufs.prs, 0, bytemuck::cast_slice(&prs));
        if carries {
            q.write_buffer(&self.bufs.carried, 0, bytemuck::cast_slice(&carried));
        }
        q.submit([]);
        self.time = state.time;
        self.stats = state.stats;
        self.speed_bits = speed.to_bits();
        Ok(())
    }
}
