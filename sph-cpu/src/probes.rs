//! The scene's probes sampled on the CPU ([`sph_core::probes`]): each
//! point's sums over the particles within the support, found through a
//! grid of the current positions.

use crate::cpu_solver::CpuSolver;
use crate::executor::Executor;
use crate::neighbour_search::PointQuery;
use nalgebra::SVector;
use sph_core::Real;
use sph_core::kernels::Kernel;
use sph_core::probes::PointSums;

impl<T: Real, const D: usize, X: Executor> CpuSolver<T, D, X> {
    /// The sums at every probe point ([`PointSums`]), in the state between
    /// two steps. Each point's sum runs over its candidates in the grid's
    /// fixed order, so serial and rayon agree bitwise.
    pub(crate) fn probe_sums(&mut self) -> Vec<PointSums> {
        let points: Vec<SVector<T, D>> = self
            .model
            .probes
            .points()
            .iter()
            .map(|p| p.map(T::of))
            .collect();
        if points.is_empty() {
            return Vec::new();
        }
        let model = &self.model;
        let h2 = model.h * model.h;
        let kernel = &model.density.kernel;
        let g = model.gravity.unwrap_or_else(SVector::zeros);
        let (x, m, rho, p) = (&self.x, &self.m, &self.rho, &self.p);
        let query = PointQuery::new(&self.exec, &model.domain, x, model.h, &mut self.probe_grid);
        let chunks = self.exec.map_chunks(points.len(), |range| {
            let mut seen = Vec::new();
            range
                .map(|k| {
                    let point = &points[k];
                    let (mut volume, mut pressure) = (T::zero(), T::zero());
                    query.candidates(point, &mut seen, |j| {
                        let j = j as usize;
                        let r = model.domain.displacement(point, &x[j]);
                        let d2 = r.norm_squared();
                        if d2 >= h2 {
                            return;
                        }
                        let vw = m[j] / rho[j] * kernel.w(d2.sqrt());
                        volume += vw;
                        // The hydrostatic head from x_j up to the point.
                        pressure += vw * (p[j] + rho[j] * g.dot(&r));
                    });
                    PointSums {
                        volume: volume.as_f64(),
                        pressure: pressure.as_f64(),
                    }
                })
                .collect::<Vec<_>>()
        });
        chunks.into_iter().flatten().collect()
    }
}
