//! A particle's neighbours as pairs: index, displacement, squared distance.

use nalgebra::SVector;
use sph_core::{Displace, Real};

/// One neighbour `j` of particle `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair<T, const D: usize> {
    /// The neighbour's index (i itself included among the neighbours).
    pub j: usize,
    /// `x_i - x_j`, through the domain's wrap ([`sph_core::Domain::displacement`]).
    pub r: SVector<T, D>,
    /// `|r|^2`.
    pub d2: T,
}

/// Calls `f` with each neighbour of the particle at `xi` as a [`Pair`], in
/// list order: the one place the CPU's pair loops form displacements,
/// through `disp` ([`sph_core::OpenAxes`] or the `&Domain`, which the
/// stages choose once per stage: `CpuSolver::displace`).
#[inline(always)]
pub fn for_each_pair<T: Real, const D: usize, P: Displace<T, D>>(
    disp: P,
    xi: SVector<T, D>,
    neighbours: &[u32],
    x: &[SVector<T, D>],
    mut f: impl FnMut(Pair<T, D>),
) {
    for &j in neighbours {
        let j = j as usize;
        let r = disp.displacement(&xi, &x[j]);
        f(Pair {
            j,
            r,
            d2: r.norm_squared(),
        });
    }
}
