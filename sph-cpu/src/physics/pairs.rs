//! A particle's neighbours as pairs: index, displacement, squared distance.

use nalgebra::SVector;
use sph_core::{Domain, Real};

/// One neighbour `j` of particle `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair<T, const D: usize> {
    /// The neighbour's index (i itself included among the neighbours).
    pub j: usize,
    /// `x_i - x_j`, through the domain's wrap ([`Domain::displacement`]).
    pub r: SVector<T, D>,
    /// `|r|^2`.
    pub d2: T,
}

/// The neighbours of the particle at `xi` as [`Pair`]s, in list order: the
/// one place the CPU forms pair displacements.
#[inline]
pub fn pairs<'a, T: Real, const D: usize>(
    domain: &'a Domain<T, D>,
    xi: SVector<T, D>,
    neighbours: &'a [u32],
    x: &'a [SVector<T, D>],
) -> impl Iterator<Item = Pair<T, D>> + 'a {
    neighbours.iter().map(move |&j| {
        let j = j as usize;
        let r = domain.displacement(&xi, &x[j]);
        Pair {
            j,
            r,
            d2: r.norm_squared(),
        }
    })
}
