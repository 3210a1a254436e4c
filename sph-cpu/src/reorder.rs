//! Z-order (Morton) reordering of particle arrays for memory locality.

use crate::spatial_hash::SpatialHash;
use nalgebra::SVector;
use sph_core::Real;

/// Interleaves the low `bits` bits of each coordinate, axis 0 lowest.
fn morton<const D: usize>(c: [u64; D], bits: u32) -> u64 {
    let mut code = 0u64;
    for b in 0..bits {
        for (k, v) in c.iter().enumerate() {
            code |= ((v >> b) & 1) << (b as usize * D + k);
        }
    }
    code
}

/// The permutation that sorts particles by the Z-order of their cells (ties
/// by current index, so the order is unique and deterministic):
/// `perm[new] = old`.
#[must_use]
pub fn z_order<T: Real, const D: usize>(x: &[SVector<T, D>], h: T) -> Vec<u32> {
    let hash = SpatialHash::new(h, x.len());
    let cells: Vec<[i64; D]> = x.iter().map(|p| hash.cell(p)).collect();
    let mut lo = [i64::MAX; D];
    for c in &cells {
        for k in 0..D {
            lo[k] = lo[k].min(c[k]);
        }
    }
    let bits = (64 / D) as u32;
    let max = (1u64 << bits) - 1;
    let mut keys: Vec<(u64, u32)> = cells
        .iter()
        .enumerate()
        .map(|(i, c)| {
            // Cells beyond the code's range (far-flung particles) saturate.
            let rel: [u64; D] = std::array::from_fn(|k| (c[k].wrapping_sub(lo[k]) as u64).min(max));
            (morton(rel, bits), i as u32)
        })
        .collect();
    keys.sort_unstable();
    keys.into_iter().map(|(_, i)| i).collect()
}

/// `v[new] = v[perm[new]]`.
pub fn permute<A: Copy>(v: &mut Vec<A>, perm: &[u32]) {
    let out: Vec<A> = perm.iter().map(|&i| v[i as usize]).collect();
    *v = out;
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn morton_interleaves_axes() {
        assert_eq!(morton([1, 0], 2), 0b01);
        assert_eq!(morton([0, 1], 2), 0b10);
        assert_eq!(morton([3, 3], 2), 0b1111);
    }

    #[test]
    fn z_order_is_a_permutation_grouping_cells() {
        let x: Vec<_> = [(3.5, 0.5), (0.5, 0.5), (0.6, 0.4), (1.5, 1.5)]
            .iter()
            .map(|&(a, b)| Vector2::new(a, b))
            .collect();
        let p = z_order(&x, 1.0);
        assert_eq!(p, vec![1, 2, 3, 0]);
    }
}
