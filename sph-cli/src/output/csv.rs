//! CSV frames.

use sph::core::Snapshot;
use std::fmt::Write;

/// Header `id,x,y,z,vx,vy,vz,density,pressure` (z and vz are 0 in 2D),
/// one row per particle in id order.
pub fn csv<const D: usize>(s: &Snapshot<D>) -> String {
    let mut out = String::with_capacity(s.len() * 160 + 64);
    out.push_str("id,x,y,z,vx,vy,vz,density,pressure\n");
    let c = |v: &nalgebra::SVector<f64, D>, k: usize| if k < D { v[k] } else { 0.0 };
    for k in 0..s.len() {
        let (x, v) = (&s.positions[k], &s.velocities[k]);
        let _ = writeln!(
            out,
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            s.ids[k],
            c(x, 0),
            c(x, 1),
            c(x, 2),
            c(v, 0),
            c(v, 1),
            c(v, 2),
            s.densities[k],
            s.pressures[k]
        );
    }
    out
}
