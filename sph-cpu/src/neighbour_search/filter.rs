//! The support filter of the list build: of a particle's candidates, those
//! closer than `h`, in candidate order. Two forms that keep the same
//! candidates in the same order: a branch-free scalar loop, and on x86-64
//! with AVX2 a left-pack of eight candidates at a time (the comparison's
//! sign bits index a table of permutations, one `vpermd` moves the kept
//! indices to the front, one store writes them).

use sph_core::Real;

/// Writes to the front of `out` the candidates whose squared distance is
/// below `h2`, in order, and returns how many.
pub(super) trait Filter: Copy {
    /// The instruction set the filter runs under, for the sums over the
    /// fresh lists ([`super::ListSum`]).
    type Simd: pulp::Simd;

    /// The instruction set's token.
    fn simd(self) -> Self::Simd;

    /// `out` is at least as long as `candidates`; `d2[k]` is candidate
    /// `k`'s squared distance. Words of `out` past the returned count are
    /// scratch. Where `kept_d2` is given (as long as `candidates`), the
    /// kept candidates' squared distances go to its front, in the same
    /// order.
    fn keep<T: Real>(
        self,
        candidates: &[u32],
        d2: &[T],
        h2: T,
        out: &mut [u32],
        kept_d2: Option<&mut [T]>,
    ) -> usize;
}

/// The scalar filter: every candidate written, the end advanced only for
/// those inside the support (about a third are kept, in no predictable
/// pattern, so a conditional push would mispredict on most of them).
#[derive(Clone, Copy, Debug)]
pub(super) struct Scalar;

impl Filter for Scalar {
    type Simd = pulp::Scalar;

    #[inline(always)]
    fn simd(self) -> pulp::Scalar {
        pulp::Scalar::new()
    }

    #[inline(always)]
    fn keep<T: Real>(
        self,
        candidates: &[u32],
        d2: &[T],
        h2: T,
        out: &mut [u32],
        kept_d2: Option<&mut [T]>,
    ) -> usize {
        scalar_keep(candidates, d2, h2, out, kept_d2)
    }
}

#[inline(always)]
fn scalar_keep<T: Real>(
    candidates: &[u32],
    d2: &[T],
    h2: T,
    out: &mut [u32],
    kept_d2: Option<&mut [T]>,
) -> usize {
    let out = &mut out[..candidates.len()];
    let mut kept = 0;
    match kept_d2 {
        None => {
            for (&j, &d) in candidates.iter().zip(d2) {
                out[kept] = j;
                kept += usize::from(d < h2);
            }
        }
        Some(kd) => {
            let kd = &mut kd[..candidates.len()];
            for (&j, &d) in candidates.iter().zip(d2) {
                out[kept] = j;
                kd[kept] = d;
                kept += usize::from(d < h2);
            }
        }
    }
    kept
}

/// For each mask of eight comparisons (bit `k` set: candidate `k` kept),
/// the positions of its set bits in ascending order, then zeros: the
/// `vpermd` indices that move the kept candidates to the front.
#[cfg(target_arch = "x86_64")]
const LEFT_PACK: [[u32; 8]; 256] = left_pack(1);

/// For each mask of four comparisons of `f64`s, the `vpermps` indices
/// that move the kept doubles (two 32-bit words each) to the front.
#[cfg(target_arch = "x86_64")]
const LEFT_PACK_64: [[u32; 8]; 16] = left_pack(2);

/// The left-pack permutations of eight 32-bit words taken as lanes of
/// `words` words each: for each mask of the lanes (bit `k`: lane `k`
/// kept), the kept lanes' words in order, then zeros.
#[cfg(target_arch = "x86_64")]
const fn left_pack<const MASKS: usize>(words: usize) -> [[u32; 8]; MASKS] {
    let lanes = 8 / words;
    let mut table = [[0u32; 8]; MASKS];
    let mut mask = 0;
    while mask < MASKS {
        let (mut lane, mut kept) = (0, 0);
        while lane < lanes {
            if mask & (1 << lane) != 0 {
                let mut w = 0;
                while w < words {
                    table[mask][words * kept + w] = (words * lane + w) as u32;
                    w += 1;
                }
                kept += 1;
            }
            lane += 1;
        }
        mask += 1;
    }
    table
}

/// The AVX2 filter (x86-64 with AVX2, FMA and the rest of pulp's x86-v3
/// level, detected at run time): blocks of eight candidates compared as
/// vectors and left-packed; the last `len % 8` by the scalar loop.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub(super) struct Avx2(pub(super) pulp::x86::V3);

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// Bit `k` set where `d2[k] < h2` (an ordered comparison: a NaN is
    /// never kept, as in the scalar `<`).
    #[inline(always)]
    fn mask8<T: Real>(self, d2: &[T; 8], h2: T) -> usize {
        use core::arch::x86_64::{__m256, __m256d, _CMP_LT_OQ};
        let avx = self.0.avx;
        if size_of::<T>() == size_of::<f32>() {
            let d = *bytemuck::cast_ref::<[T; 8], [f32; 8]>(d2);
            let h: f32 = bytemuck::cast(h2);
            let lt = avx._mm256_cmp_ps::<_CMP_LT_OQ>(
                pulp::cast::<[f32; 8], __m256>(d),
                avx._mm256_set1_ps(h),
            );
            avx._mm256_movemask_ps(lt) as usize
        } else {
            let h = avx._mm256_set1_pd(bytemuck::cast::<T, f64>(h2));
            let [a, b]: [[f64; 4]; 2] = *bytemuck::cast_ref::<[T; 8], [[f64; 4]; 2]>(d2);
            let lo = avx._mm256_cmp_pd::<_CMP_LT_OQ>(pulp::cast::<[f64; 4], __m256d>(a), h);
            let hi = avx._mm256_cmp_pd::<_CMP_LT_OQ>(pulp::cast::<[f64; 4], __m256d>(b), h);
            (avx._mm256_movemask_pd(lo) | (avx._mm256_movemask_pd(hi) << 4)) as usize
        }
    }
}

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// The block's kept squared distances, left-packed by the mask's
    /// permutation, to the front of `out` (eight words written).
    #[inline(always)]
    fn pack_d2<T: Real>(self, d2: &[T; 8], mask: usize, out: &mut [T]) {
        use core::arch::x86_64::{__m256, __m256i};
        let avx2 = self.0.avx2;
        if size_of::<T>() == size_of::<f32>() {
            let d = *bytemuck::cast_ref::<[T; 8], [f32; 8]>(d2);
            let packed = avx2._mm256_permutevar8x32_ps(
                pulp::cast::<[f32; 8], __m256>(d),
                pulp::cast::<[u32; 8], __m256i>(LEFT_PACK[mask]),
            );
            let out: &mut [f32] = bytemuck::cast_slice_mut(&mut out[..8]);
            out.copy_from_slice(&pulp::cast::<__m256, [f32; 8]>(packed));
        } else {
            // Each half of four doubles packed on its own, the second
            // written after the first's kept ones.
            let halves = bytemuck::cast_ref::<[T; 8], [[f32; 8]; 2]>(d2);
            let mut at = 0;
            for (half, m) in halves.iter().zip([mask & 15, mask >> 4]) {
                let packed = avx2._mm256_permutevar8x32_ps(
                    pulp::cast::<[f32; 8], __m256>(*half),
                    pulp::cast::<[u32; 8], __m256i>(LEFT_PACK_64[m]),
                );
                let out: &mut [f32] = bytemuck::cast_slice_mut(&mut out[at..at + 4]);
                out.copy_from_slice(&pulp::cast::<__m256, [f32; 8]>(packed));
                at += m.count_ones() as usize;
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
impl Filter for Avx2 {
    type Simd = pulp::x86::V3;

    #[inline(always)]
    fn simd(self) -> pulp::x86::V3 {
        self.0
    }

    #[inline(always)]
    fn keep<T: Real>(
        self,
        candidates: &[u32],
        d2: &[T],
        h2: T,
        out: &mut [u32],
        mut kept_d2: Option<&mut [T]>,
    ) -> usize {
        use core::arch::x86_64::__m256i;
        let avx2 = self.0.avx2;
        let (blocks, rest) = candidates.as_chunks::<8>();
        let (d2_blocks, d2_rest) = d2.as_chunks::<8>();
        let mut kept = 0;
        for (c, d) in blocks.iter().zip(d2_blocks) {
            let mask = self.mask8(d, h2);
            let packed = avx2._mm256_permutevar8x32_epi32(
                pulp::cast::<[u32; 8], __m256i>(*c),
                pulp::cast::<[u32; 8], __m256i>(LEFT_PACK[mask]),
            );
            // kept <= the candidates before this block, so the eight
            // words fit within the block's own place.
            out[kept..kept + 8].copy_from_slice(&pulp::cast::<__m256i, [u32; 8]>(packed));
            if let Some(kd) = kept_d2.as_deref_mut() {
                self.pack_d2(d, mask, &mut kd[kept..kept + 8]);
            }
            kept += mask.count_ones() as usize;
        }
        kept + scalar_keep(
            rest,
            d2_rest,
            h2,
            &mut out[kept..],
            kept_d2.map(|kd| &mut kd[kept..]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Candidates `0..len` at squared distances from a fixed pseudo-random
    /// sequence, a fraction of them exactly at `h2`, one NaN.
    fn case<T: Real>(len: usize, seed: u64) -> (Vec<u32>, Vec<T>) {
        let mut s = seed;
        let d2 = (0..len)
            .map(|k| {
                s = s
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                let u = (s >> 33) as f64 / f64::from(1u32 << 31);
                match k % 13 {
                    5 => T::one(),
                    11 if k == 11 => T::of(f64::NAN),
                    _ => T::of(2.0 * u),
                }
            })
            .collect();
        ((0..len as u32).map(|j| j * 7 + 3).collect(), d2)
    }

    fn expected<T: Real>(c: &[u32], d2: &[T], h2: T) -> Vec<u32> {
        c.iter()
            .zip(d2)
            .filter(|(_, d)| **d < h2)
            .map(|(&j, _)| j)
            .collect()
    }

    #[test]
    fn the_left_pack_tables_list_each_masks_lanes_in_order() {
        #[cfg(target_arch = "x86_64")]
        for (mask, row) in LEFT_PACK.iter().enumerate() {
            let bits: Vec<u32> = (0..8).filter(|b| mask & (1 << b) != 0).collect();
            assert_eq!(&row[..bits.len()], &bits[..], "mask {mask:#010b}");
        }
        #[cfg(target_arch = "x86_64")]
        for (mask, row) in LEFT_PACK_64.iter().enumerate() {
            let words: Vec<u32> = (0..4)
                .filter(|b| mask & (1 << b) != 0)
                .flat_map(|b| [2 * b, 2 * b + 1])
                .collect();
            assert_eq!(&row[..words.len()], &words[..], "mask {mask:#06b}");
        }
    }

    fn each_filter_keeps_the_candidates_inside_in_order<T: Real>() {
        let h2 = T::one();
        for len in 0..70 {
            for seed in 0..4 {
                let (c, d2) = case::<T>(len, seed);
                let want = expected(&c, &d2, h2);
                let want_d2: Vec<T> = want.iter().map(|&j| d2[((j - 3) / 7) as usize]).collect();
                let mut out = vec![u32::MAX; len];
                let kept = Scalar.keep(&c, &d2, h2, &mut out, None);
                assert_eq!(&out[..kept], &want[..], "scalar, {len} candidates");
                let mut kd = vec![T::of(-1.0); len];
                let kept = Scalar.keep(&c, &d2, h2, &mut out, Some(&mut kd));
                assert_eq!(&out[..kept], &want[..], "scalar, {len} candidates");
                assert_eq!(&kd[..kept], &want_d2[..], "scalar, {len} distances");
                #[cfg(target_arch = "x86_64")]
                if let Some(v3) = pulp::x86::V3::try_new() {
                    let mut out = vec![u32::MAX; len];
                    let kept = v3.vectorize(|| Avx2(v3).keep(&c, &d2, h2, &mut out, None));
                    assert_eq!(&out[..kept], &want[..], "avx2, {len} candidates");
                    let mut kd = vec![T::of(-1.0); len];
                    let kept = v3.vectorize(|| Avx2(v3).keep(&c, &d2, h2, &mut out, Some(&mut kd)));
                    assert_eq!(&out[..kept], &want[..], "avx2, {len} candidates");
                    assert_eq!(&kd[..kept], &want_d2[..], "avx2, {len} distances");
                }
            }
        }
    }

    #[test]
    fn each_filter_keeps_the_candidates_inside_in_order_f32() {
        each_filter_keeps_the_candidates_inside_in_order::<f32>();
    }

    #[test]
    fn each_filter_keeps_the_candidates_inside_in_order_f64() {
        each_filter_keeps_the_candidates_inside_in_order::<f64>();
    }
}
