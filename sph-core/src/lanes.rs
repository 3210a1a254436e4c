//! The scalar type's SIMD lanes for the CPU's pair loops: [`Real`]'s
//! vectors under one of pulp's instruction sets, and the block of
//! neighbours a lane sum is defined over.
//!
//! A sum by lanes deals a particle's neighbours round [`BLOCK`] partial
//! sums (neighbour `k` of its list to partial `k % BLOCK`) and joins the
//! partials in block order at the end ([`join`]). The block is fixed,
//! whatever width the instruction set has (one lane without SIMD, four or
//! eight with SSE, NEON or AVX2), and the lane operations are those of
//! the scalar code, each correctly rounded (no fused multiply-add), so a
//! sum by lanes is bitwise the same on every machine and under every
//! dispatch, serial or parallel.
//!
//! [`Real`]: crate::Real

use bytemuck::Pod;
use std::fmt::Debug;
use std::marker::PhantomData;

pub use pulp::{Arch, Scalar, Simd, WithSimd};

/// Neighbours a block of a lane sum: the number of partial sums, whatever
/// the instruction set's width (see the module's documentation).
pub const BLOCK: usize = 8;

/// `f32` and `f64` as lanes of pulp's vectors: the operations the pair
/// loops use, each the scalar operation lane by lane.
pub trait LaneReal: Copy + Pod + Debug {
    /// A vector of this type's lanes under `S`.
    type V<S: Simd>: Copy + Pod + Debug;
    /// A lane mask under `S`.
    type M<S: Simd>: Copy;
    /// Lanes in one vector under `S`.
    fn lanes<S: Simd>() -> usize;
    /// Every lane `v`.
    fn splat<S: Simd>(s: S, v: Self) -> Self::V<S>;
    /// `a + b`.
    fn add<S: Simd>(s: S, a: Self::V<S>, b: Self::V<S>) -> Self::V<S>;
    /// `a - b`.
    fn sub<S: Simd>(s: S, a: Self::V<S>, b: Self::V<S>) -> Self::V<S>;
    /// `a * b`.
    fn mul<S: Simd>(s: S, a: Self::V<S>, b: Self::V<S>) -> Self::V<S>;
    /// `a / b`.
    fn div<S: Simd>(s: S, a: Self::V<S>, b: Self::V<S>) -> Self::V<S>;
    /// The square root.
    fn sqrt<S: Simd>(s: S, a: Self::V<S>) -> Self::V<S>;
    /// `a < b`.
    fn less_than<S: Simd>(s: S, a: Self::V<S>, b: Self::V<S>) -> Self::M<S>;
    /// `a <= b`.
    fn less_equal<S: Simd>(s: S, a: Self::V<S>, b: Self::V<S>) -> Self::M<S>;
    /// Both masks.
    fn and<S: Simd>(s: S, a: Self::M<S>, b: Self::M<S>) -> Self::M<S>;
    /// `yes` where `m`, else `no`.
    fn select<S: Simd>(s: S, m: Self::M<S>, yes: Self::V<S>, no: Self::V<S>) -> Self::V<S>;
}

macro_rules! lane_real {
    ($t:ty, $v:ident, $m:ident, $lanes:ident, $splat:ident, $add:ident, $sub:ident, $mul:ident,
     $div:ident, $sqrt:ident, $lt:ident, $le:ident, $and:ident, $select:ident) => {
        impl LaneReal for $t {
            type V<S: Simd> = S::$v;
            type M<S: Simd> = S::$m;
            #[inline(always)]
            fn lanes<S: Simd>() -> usize {
                S::$lanes
            }
            #[inline(always)]
            fn splat<S: Simd>(s: S, v: Self) -> S::$v {
                s.$splat(v)
            }
            #[inline(always)]
            fn add<S: Simd>(s: S, a: S::$v, b: S::$v) -> S::$v {
                s.$add(a, b)
            }
            #[inline(always)]
            fn sub<S: Simd>(s: S, a: S::$v, b: S::$v) -> S::$v {
                s.$sub(a, b)
            }
            #[inline(always)]
            fn mul<S: Simd>(s: S, a: S::$v, b: S::$v) -> S::$v {
                s.$mul(a, b)
            }
            #[inline(always)]
            fn div<S: Simd>(s: S, a: S::$v, b: S::$v) -> S::$v {
                s.$div(a, b)
            }
            #[inline(always)]
            fn sqrt<S: Simd>(s: S, a: S::$v) -> S::$v {
                s.$sqrt(a)
            }
            #[inline(always)]
            fn less_than<S: Simd>(s: S, a: S::$v, b: S::$v) -> S::$m {
                s.$lt(a, b)
            }
            #[inline(always)]
            fn less_equal<S: Simd>(s: S, a: S::$v, b: S::$v) -> S::$m {
                s.$le(a, b)
            }
            #[inline(always)]
            fn and<S: Simd>(s: S, a: S::$m, b: S::$m) -> S::$m {
                s.$and(a, b)
            }
            #[inline(always)]
            fn select<S: Simd>(s: S, m: S::$m, yes: S::$v, no: S::$v) -> S::$v {
                s.$select(m, yes, no)
            }
        }
    };
}

lane_real!(
    f32,
    f32s,
    m32s,
    F32_LANES,
    splat_f32s,
    add_f32s,
    sub_f32s,
    mul_f32s,
    div_f32s,
    sqrt_f32s,
    less_than_f32s,
    less_than_or_equal_f32s,
    and_m32s,
    select_f32s
);
lane_real!(
    f64,
    f64s,
    m64s,
    F64_LANES,
    splat_f64s,
    add_f64s,
    sub_f64s,
    mul_f64s,
    div_f64s,
    sqrt_f64s,
    less_than_f64s,
    less_than_or_equal_f64s,
    and_m64s,
    select_f64s
);

/// The lane operations of `T` under the instruction set `S`, as methods:
/// what the kernels' lane forms and the pair loops are written with.
#[derive(Clone, Copy, Debug)]
pub struct Lanes<S, T> {
    simd: S,
    real: PhantomData<T>,
}

impl<S: Simd, T: LaneReal> Lanes<S, T> {
    /// `T`'s lanes under `simd`.
    #[inline(always)]
    pub fn new(simd: S) -> Self {
        Self {
            simd,
            real: PhantomData,
        }
    }

    /// Lanes in one vector (1, 2, 4, 8 or 16 by type and instruction set).
    #[inline(always)]
    #[must_use]
    pub fn width(self) -> usize {
        T::lanes::<S>()
    }

    /// Vectors in one [`BLOCK`]; `None` where a vector is wider than a
    /// block or does not divide it (the caller then takes [`Scalar`]).
    #[inline(always)]
    #[must_use]
    pub fn per_block(self) -> Option<usize> {
        let w = self.width();
        (w <= BLOCK && BLOCK.is_multiple_of(w)).then(|| BLOCK / w)
    }

    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(self, v: T) -> T::V<S> {
        T::splat(self.simd, v)
    }
    /// `a + b`.
    #[inline(always)]
    pub fn add(self, a: T::V<S>, b: T::V<S>) -> T::V<S> {
        T::add(self.simd, a, b)
    }
    /// `a - b`.
    #[inline(always)]
    pub fn sub(self, a: T::V<S>, b: T::V<S>) -> T::V<S> {
        T::sub(self.simd, a, b)
    }
    /// `a * b`.
    #[inline(always)]
    pub fn mul(self, a: T::V<S>, b: T::V<S>) -> T::V<S> {
        T::mul(self.simd, a, b)
    }
    /// `a / b`.
    #[inline(always)]
    pub fn div(self, a: T::V<S>, b: T::V<S>) -> T::V<S> {
        T::div(self.simd, a, b)
    }
    /// The square root.
    #[inline(always)]
    pub fn sqrt(self, a: T::V<S>) -> T::V<S> {
        T::sqrt(self.simd, a)
    }
    /// `a < b`.
    #[inline(always)]
    pub fn less_than(self, a: T::V<S>, b: T::V<S>) -> T::M<S> {
        T::less_than(self.simd, a, b)
    }
    /// `a <= b`.
    #[inline(always)]
    pub fn less_equal(self, a: T::V<S>, b: T::V<S>) -> T::M<S> {
        T::less_equal(self.simd, a, b)
    }
    /// Both masks.
    #[inline(always)]
    pub fn and(self, a: T::M<S>, b: T::M<S>) -> T::M<S> {
        T::and(self.simd, a, b)
    }
    /// `yes` where `m`, else `no`.
    #[inline(always)]
    pub fn select(self, m: T::M<S>, yes: T::V<S>, no: T::V<S>) -> T::V<S> {
        T::select(self.simd, m, yes, no)
    }

    /// `f` applied lane by lane: the lane form of a scalar function that
    /// has none of its own (bitwise `f`'s values).
    #[inline(always)]
    pub fn each(self, a: T::V<S>, f: impl Fn(T) -> T) -> T::V<S> {
        let mut out = a;
        for v in bytemuck::cast_slice_mut::<T::V<S>, T>(std::slice::from_mut(&mut out)) {
            *v = f(*v);
        }
        out
    }

    /// One vector from `width()` values.
    #[inline(always)]
    pub fn load(self, values: &[T]) -> T::V<S> {
        bytemuck::pod_read_unaligned(bytemuck::cast_slice(values))
    }

    /// A vector's lanes written to `out` (`width()` long).
    #[inline(always)]
    pub fn store(self, v: T::V<S>, out: &mut [T]) {
        out.copy_from_slice(bytemuck::cast_slice(std::slice::from_ref(&v)));
    }
}

/// The partial sums of a lane sum joined in block order:
/// `((p_0 + p_1) + p_2) + ...`.
#[inline(always)]
pub fn join<T: crate::Real>(partials: &[T; BLOCK]) -> T {
    partials[1..].iter().fold(partials[0], |s, &p| s + p)
}
