//! The 2D density pair loop, `rho_i = sum_j m_j W(|x_i - x_j|)` with
//! Wendland C2, two ways over the same neighbour lists: scalar in list
//! order (the solver's loop today) and by lanes with `pulp` (eight
//! neighbours a vector under x86-64-v3, run-time dispatch, partial sums
//! per lane joined at the end). A feasibility measurement for issue 18's
//! SIMD over neighbours, not the solver's code: it checks that the two
//! agree to f32 rounding and times both in one process, alternately, so
//! the VM's drift hits both alike. f32, a jittered 316 x 316 lattice,
//! h = 2.6 dx (21 neighbours, as dam-break-2d).
//!
//! `cargo bench --bench density_lanes`

#![allow(clippy::print_stdout)] // a benchmark reports

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector2;
use sph::core::Domain;
use sph::core::kernels::{Kernel, WendlandC2};
use sph::cpu::Serial;
use sph::cpu::neighbour_search::{Grid, NeighbourList, build};
use std::time::Duration;

/// Neighbours a block: one `f32x8` under x86-64-v3.
const BLOCK: usize = 8;

/// One chunk of particles' densities by lanes.
struct Lanes<'a> {
    x: &'a [f32],
    y: &'a [f32],
    m: &'a [f32],
    list: &'a NeighbourList,
    start: usize,
    h: f32,
    /// `W(0)`, Wendland C2's `sigma / h^2`.
    w0: f32,
    out: &'a mut [f32],
}

impl pulp::WithSimd for Lanes<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        // A block must fill whole vectors: the arrays' remainders are not
        // summed. (With pulp's x86-v3 level the lanes are 1, 4 or 8.)
        assert!(
            BLOCK.is_multiple_of(S::F32_LANES),
            "{BLOCK} neighbours a block, {} lanes",
            S::F32_LANES
        );
        let splat = |v| simd.splat_f32s(v);
        let (inv_h, h, one, four, w0, zero) = (
            splat(1.0 / self.h),
            splat(self.h),
            splat(1.0),
            splat(4.0),
            splat(self.w0),
            splat(0.0),
        );
        for (o, i) in (0..self.out.len()).map(|k| (k, self.start + k)) {
            let (xi, yi) = (splat(self.x[i]), splat(self.y[i]));
            let mut acc = zero;
            for block in self.list.of(i).chunks(BLOCK) {
                // Lanes past a short block's end sit 2 h away: weight 0.
                let mut bx = [self.x[i]; BLOCK];
                let mut by = [self.y[i] + 2.0 * self.h; BLOCK];
                let mut bm = [0.0f32; BLOCK];
                for (k, &j) in block.iter().enumerate() {
                    let j = j as usize;
                    (bx[k], by[k], bm[k]) = (self.x[j], self.y[j], self.m[j]);
                }
                let (vx, _) = S::as_simd_f32s(&bx);
                let (vy, _) = S::as_simd_f32s(&by);
                let (vm, _) = S::as_simd_f32s(&bm);
                for ((&cx, &cy), &cm) in vx.iter().zip(vy).zip(vm) {
                    let (dx, dy) = (simd.sub_f32s(xi, cx), simd.sub_f32s(yi, cy));
                    let d2 = simd.add_f32s(simd.mul_f32s(dx, dx), simd.mul_f32s(dy, dy));
                    let d = simd.sqrt_f32s(d2);
                    let q = simd.mul_f32s(d, inv_h);
                    let a = simd.sub_f32s(one, q);
                    let a2 = simd.mul_f32s(a, a);
                    let w = simd.mul_f32s(
                        simd.mul_f32s(simd.mul_f32s(w0, a2), a2),
                        simd.add_f32s(one, simd.mul_f32s(four, q)),
                    );
                    let w = simd.select_f32s(simd.less_than_f32s(d, h), w, zero);
                    acc = simd.add_f32s(acc, simd.mul_f32s(cm, w));
                }
            }
            self.out[o] = simd.reduce_sum_f32s(acc);
        }
    }
}

fn density_lanes(c: &mut Criterion) {
    let side = 316usize;
    let dx = 1.0f32 / side as f32;
    let h = 2.6 * dx;
    // A lattice jittered by a tenth of a spacing, in row order.
    let x: Vec<Vector2<f32>> = (0..side * side)
        .map(|k| {
            let (a, b) = (k / side, k % side);
            let jitter = ((a * 7919 + b * 104_729) % 1000) as f32 / 1000.0 - 0.5;
            Vector2::new(
                (b as f32 + 0.5 + 0.1 * jitter) * dx,
                (a as f32 + 0.5 - 0.1 * jitter) * dx,
            )
        })
        .collect();
    let n = x.len();
    let m = vec![1000.0 * dx * dx; n];
    let mut list = NeighbourList::default();
    build(
        &Serial,
        &Domain::open(),
        &x,
        h,
        &mut Grid::default(),
        &mut list,
    );
    let kernel = WendlandC2::<f32, 2>::new(h).unwrap_or_else(|e| panic!("{e}"));
    let (xs, ys): (Vec<f32>, Vec<f32>) = x.iter().map(|p| (p.x, p.y)).unzip();
    let arch = pulp::Arch::new();
    let w0 = kernel.w(0.0);
    let scalar = |out: &mut [f32]| {
        for (i, rho) in out.iter_mut().enumerate() {
            let mut sum = 0.0f32;
            for &j in list.of(i) {
                let j = j as usize;
                sum += m[j] * kernel.w((x[i] - x[j]).norm_squared().sqrt());
            }
            *rho = sum;
        }
    };
    // List order dealt round eight accumulators (neighbour k to k % 8),
    // joined in a fixed order: the lanes' order, in scalar code.
    let split = |out: &mut [f32]| {
        for (i, rho) in out.iter_mut().enumerate() {
            let mut acc = [0.0f32; BLOCK];
            for block in list.of(i).chunks(BLOCK) {
                for (a, &j) in acc.iter_mut().zip(block) {
                    let j = j as usize;
                    *a += m[j] * kernel.w((x[i] - x[j]).norm_squared().sqrt());
                }
            }
            *rho = acc.iter().sum();
        }
    };
    let lanes = |out: &mut [f32]| {
        for (c, chunk) in out.chunks_mut(512).enumerate() {
            arch.dispatch(Lanes {
                x: &xs,
                y: &ys,
                m: &m,
                list: &list,
                start: 512 * c,
                h,
                w0,
                out: chunk,
            });
        }
    };
    let (mut a, mut b) = (vec![0.0f32; n], vec![0.0f32; n]);
    scalar(&mut a);
    lanes(&mut b);
    let worst = a
        .iter()
        .zip(&b)
        .map(|(s, l)| ((s - l) / s).abs())
        .fold(0.0f32, f32::max);
    println!(
        "density_lanes: {n} particles, {:.1} pairs a particle, lanes against list order: largest relative difference {worst:.2e}",
        list.pairs() as f64 / n as f64
    );
    assert!(
        worst < 1e-5,
        "the lanes disagree with the scalar sums: {worst:e}"
    );
    let mut group = c.benchmark_group("density_lanes");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function(BenchmarkId::new("list-order", n), |bench| {
        bench.iter(|| scalar(&mut a));
    });
    group.bench_function(BenchmarkId::new("eight-accumulators", n), |bench| {
        bench.iter(|| split(&mut a));
    });
    group.bench_function(BenchmarkId::new("pulp-lanes", n), |bench| {
        bench.iter(|| lanes(&mut b));
    });
    group.finish();
}

criterion_group!(benches, density_lanes);
criterion_main!(benches);
