//! Contract: every kernel's lane forms (`Kernel::w_lanes`,
//! `Kernel::grad_factor_lanes`) are bitwise its scalar `w` and
//! `grad_factor`, in 2D and 3D, f32 and f64, for any support h in [1e-4,
//! 1e4] and any r in [0, 1.5 h] (the centre, the cubic spline's kink at h
//! / 2, the support's edge and beyond included), under pulp's scalar
//! fallback and under the instruction set this machine dispatches to. So
//! a sum by lanes differs from the list-order sum only by its order, the
//! same on every machine.

use crate::support::log_uniform;

use proptest::prelude::*;
use sph_core::Real;
use sph_core::kernels::{AnyKernel, Kernel, KernelKind};
use sph_core::lanes::{Arch, Lanes, Scalar, Simd, WithSimd};
use std::marker::PhantomData;

/// `w_lanes` over `r`, a vector at a time (the tail scalar), under `S`.
struct Values<'a, T, K, const D: usize> {
    kernel: &'a K,
    r: &'a [T],
    /// `grad_factor` instead of `w`.
    grad: bool,
    dim: PhantomData<[(); D]>,
}

impl<T: Real, K: Kernel<T, D>, const D: usize> WithSimd for Values<'_, T, K, D> {
    type Output = Vec<T>;
    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Vec<T> {
        let l = Lanes::<S, T>::new(simd);
        let mut out = vec![T::zero(); self.r.len()];
        let w = l.width();
        for (o, r) in out.chunks_exact_mut(w).zip(self.r.chunks_exact(w)) {
            let r = l.load(r);
            l.store(
                if self.grad {
                    self.kernel.grad_factor_lanes(l, r)
                } else {
                    self.kernel.w_lanes(l, r)
                },
                o,
            );
        }
        let done = self.r.len() / w * w;
        for (o, &r) in out[done..].iter_mut().zip(&self.r[done..]) {
            *o = if self.grad {
                self.kernel.grad_factor(r)
            } else {
                self.kernel.w(r)
            };
        }
        out
    }
}

/// Distances over `[0, 1.5 h]` from `u`, with the special points.
fn distances<T: Real>(h: f64, u: &[f64]) -> Vec<T> {
    let mut r: Vec<T> = u.iter().map(|u| T::of(1.5 * h * u)).collect();
    let h = T::of(h);
    let half = h * T::of(0.5);
    r.extend([
        T::zero(),
        half,
        h,
        h * T::of(1.0 - 1e-7),
        h * T::of(1.0 + 1e-7),
    ]);
    r.extend([half * T::of(1.0 - 1e-7), half * T::of(1.0 + 1e-7)]);
    r
}

fn check<T: Real, const D: usize>(
    kind: KernelKind,
    h: f64,
    u: &[f64],
) -> Result<(), TestCaseError> {
    let kernel = AnyKernel::<T, D>::new(kind, T::of(h)).unwrap();
    let r = distances::<T>(h, u);
    for grad in [false, true] {
        let scalar: Vec<T> = r
            .iter()
            .map(|&r| {
                if grad {
                    kernel.grad_factor(r)
                } else {
                    kernel.w(r)
                }
            })
            .collect();
        let what = if grad { "grad_factor" } else { "W" };
        let values = || Values::<T, _, D> {
            kernel: &kernel,
            r: &r,
            grad,
            dim: PhantomData,
        };
        for (name, lanes) in [
            ("pulp's scalar", values().with_simd(Scalar::new())),
            ("this machine's dispatch", Arch::new().dispatch(values())),
        ] {
            for ((r, s), l) in r.iter().zip(&scalar).zip(&lanes) {
                prop_assert!(
                    s.as_f64().to_bits() == l.as_f64().to_bits(),
                    "{kind:?} {D}D {}: {what}({r}) = {s} scalar, {l} by lanes under {name}",
                    T::NAME
                );
            }
        }
    }
    Ok(())
}

fn kinds() -> impl Strategy<Value = KernelKind> {
    prop::sample::select(KernelKind::ALL.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn lane_forms_are_the_scalar_kernels_bitwise(
        kind in kinds(),
        h in log_uniform(1e-4, 1e4),
        u in prop::collection::vec(0.0f64..1.0, 61),
    ) {
        check::<f32, 2>(kind, h, &u)?;
        check::<f32, 3>(kind, h, &u)?;
        check::<f64, 2>(kind, h, &u)?;
        check::<f64, 3>(kind, h, &u)?;
    }
}
