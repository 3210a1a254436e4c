//! Cells of size h, hashed into a power-of-two table.

use nalgebra::SVector;
use sph_core::Real;

/// Integer cell coordinates of a point: `floor(x / h)` per axis.
pub type Cell<const D: usize> = [i64; D];

/// Maps points to cells of side `h` and cells to buckets of a hash table of
/// `2^k >= 2 n` entries, so that the domain needs no bounds (spatial hashing,
/// after Teschner et al. 2003, "Optimized spatial hashing for collision
/// detection of deformable objects", with a 64-bit mixer in place of their
/// modulo of three primes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialHash<T> {
    inv_h: T,
    mask: u64,
}

impl<T: Real> SpatialHash<T> {
    /// A hash for cell size `h` and `n` particles.
    #[must_use]
    pub fn new(h: T, n: usize) -> Self {
        let size = (2 * n.max(1)).next_power_of_two() as u64;
        Self {
            inv_h: T::one() / h,
            mask: size - 1,
        }
    }

    /// Number of buckets.
    #[must_use]
    pub fn buckets(&self) -> usize {
        (self.mask + 1) as usize
    }

    /// The cell holding `x`. Coordinates beyond `i64` saturate (such a
    /// particle is stopped by the stability guard long before).
    #[inline]
    pub fn cell<const D: usize>(&self, x: &SVector<T, D>) -> Cell<D> {
        std::array::from_fn(|k| (x[k] * self.inv_h).floor().as_f64() as i64)
    }

    /// The bucket of a cell.
    #[inline]
    pub fn bucket<const D: usize>(&self, c: &Cell<D>) -> usize {
        let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
        for &v in c {
            h = (h ^ v as u64).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            h ^= h >> 31;
        }
        h = h.wrapping_mul(0x94d0_49bb_1331_11eb);
        h ^= h >> 29;
        (h & self.mask) as usize
    }
}

/// The `3^D` cell offsets around a cell, in a fixed order.
#[must_use]
pub fn stencil<const D: usize>() -> Vec<Cell<D>> {
    let mut out = Vec::with_capacity(3usize.pow(D as u32));
    for k in 0..3usize.pow(D as u32) {
        let mut m = k;
        out.push(std::array::from_fn(|_| {
            let o = (m % 3) as i64 - 1;
            m /= 3;
            o
        }));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn negative_coordinates_floor_down() {
        let h = SpatialHash::<f64>::new(0.5, 10);
        assert_eq!(h.cell(&Vector2::new(-0.1, 0.6)), [-1, 1]);
        assert_eq!(h.buckets(), 32);
    }

    #[test]
    fn stencil_has_every_offset_once() {
        let s = stencil::<3>();
        assert_eq!(s.len(), 27);
        let mut sorted = s.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), 27);
    }
}
