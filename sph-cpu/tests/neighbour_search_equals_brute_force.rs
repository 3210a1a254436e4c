//! Contract: for every particle, the neighbour list is exactly the set of
//! particles j (itself included) with `|x_i - x_j|^2 < h^2`, as a brute-force
//! double loop finds them, for random, clustered, coincident, far-flung and
//! negative-coordinate particles and for many particles in one cell, in 2D
//! and 3D, f32 and f64; building twice gives the same lists in the same
//! order, on either executor; in periodic boxes, the minimum image's set.
//! Compact clouds are numbered in a dense box of cells, far-flung ones by
//! the hash: both are checked, and lattices whose pairs lie at exactly h
//! and whose points lie on the cells' faces. A stencil missing a cell (or its wrap), a
//! hash collision visited twice or a fixed per-cell capacity fails this.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use nalgebra::SVector;
use proptest::prelude::*;
use sph_core::Real;
use sph_cpu::neighbour_search::{Grid, NeighbourList, build};

fn list_of<T: Real, const D: usize, X: sph_cpu::Executor>(
    exec: &X,
    x: &[SVector<T, D>],
    h: T,
) -> NeighbourList {
    let mut list = NeighbourList::default();
    build(
        exec,
        &sph_core::Domain::open(),
        x,
        h,
        &mut Grid::default(),
        &mut list,
    );
    list
}
use sph_cpu::{Rayon, Serial};

/// Point clouds of the named kinds, in units of h = 1.
fn cloud<const D: usize>() -> impl Strategy<Value = Vec<[f64; D]>> {
    let uniform = prop::collection::vec(proptest::array::uniform::<_, D>(-5.0..5.0f64), 1..400);
    let clustered = (
        prop::collection::vec(proptest::array::uniform::<_, D>(-20.0..20.0f64), 1..5),
        prop::collection::vec(
            (0usize..5, proptest::array::uniform::<_, D>(-0.7..0.7f64)),
            1..300,
        ),
    )
        .prop_map(|(centres, offs)| {
            offs.into_iter()
                .map(|(c, o)| std::array::from_fn(|k| centres[c % centres.len()][k] + o[k]))
                .collect()
        });
    let coincident = (
        proptest::array::uniform::<_, D>(-3.0..3.0f64),
        1usize..200,
        prop::collection::vec(proptest::array::uniform::<_, D>(-3.0..3.0f64), 0..50),
    )
        .prop_map(|(p, n, rest)| std::iter::repeat_n(p, n).chain(rest).collect());
    let far_flung = prop::collection::vec(
        (
            proptest::array::uniform::<_, D>(-1e6..1e6f64),
            proptest::array::uniform::<_, D>(-1.5..1.5f64),
            1usize..6,
        ),
        1..60,
    )
    .prop_map(|groups| {
        groups
            .into_iter()
            .flat_map(|(c, o, n)| {
                (0..n).map(move |k| std::array::from_fn(|d| c[d] + o[d] * k as f64 / 3.0))
            })
            .collect()
    });
    let one_cell = prop::collection::vec(proptest::array::uniform::<_, D>(0.0..0.999f64), 50..600);
    // Lattices of spacing h / m: pairs at exactly h and points on the
    // cells' faces.
    let lattice = (
        1u32..5,
        2usize..12,
        prop::sample::select(vec![0.0, -3.7, 41.3]),
    )
        .prop_map(|(m, side, origin)| {
            let count = side.pow(D as u32);
            (0..count)
                .map(|i| {
                    let mut rest = i;
                    std::array::from_fn(|_| {
                        let c = rest % side;
                        rest /= side;
                        origin + c as f64 / f64::from(m)
                    })
                })
                .collect()
        });
    prop_oneof![uniform, clustered, coincident, far_flung, one_cell, lattice]
}

fn check<T: Real, const D: usize>(points: &[[f64; D]], h: f64) -> Result<(), TestCaseError> {
    let h = T::of(h);
    let x: Vec<SVector<T, D>> = points
        .iter()
        .map(|p| SVector::from_fn(|k, _| T::of(p[k]) * h))
        .collect();
    let list = list_of(&Serial, &x, h);
    let h2 = h * h;
    for i in 0..x.len() {
        let mut got: Vec<u32> = list.of(i).to_vec();
        got.sort_unstable();
        let want: Vec<u32> = (0..x.len() as u32)
            .filter(|&j| (x[j as usize] - x[i]).norm_squared() < h2)
            .collect();
        prop_assert_eq!(&got, &want, "particle {} of {}", i, x.len());
    }
    let again = list_of(&Rayon::with_threads(3).unwrap(), &x, h);
    prop_assert_eq!(&again, &list, "rebuild on rayon gives a different order");
    // Reusing a list built for other particles must give the same result.
    let mut reused = list_of(&Serial, &x[..x.len() / 2], h * T::of(1.5));
    build(
        &Serial,
        &sph_core::Domain::open(),
        &x,
        h,
        &mut Grid::default(),
        &mut reused,
    );
    prop_assert_eq!(&reused, &list);
    prop_assert_eq!(reused.pairs(), list.pairs());
    prop_assert_eq!(reused.stats(), list.stats());
    // And the other way: storage holding longer lists than the new build
    // writes (the filter writes into kept storage without clearing it).
    let half = &x[..x.len().div_ceil(2)];
    let fresh = list_of(&Serial, half, h);
    let mut shrunk = list_of(&Serial, &x, h * T::of(1.5));
    build(
        &Serial,
        &sph_core::Domain::open(),
        half,
        h,
        &mut Grid::default(),
        &mut shrunk,
    );
    prop_assert_eq!(&shrunk, &fresh);
    prop_assert_eq!(shrunk.pairs(), fresh.pairs());
    for i in 0..half.len() {
        prop_assert_eq!(shrunk.of(i), fresh.of(i));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn neighbours_are_brute_force_2d(points in cloud::<2>(), h in prop::sample::select(vec![1e-3, 0.37, 1.0, 250.0])) {
        check::<f64, 2>(&points, h)?;
        check::<f32, 2>(&points, h)?;
    }

    #[test]
    fn neighbours_are_brute_force_3d(points in cloud::<3>(), h in prop::sample::select(vec![1e-3, 0.37, 1.0, 250.0])) {
        check::<f64, 3>(&points, h)?;
        check::<f32, 3>(&points, h)?;
    }
}

#[test]
fn thousands_of_particles_in_one_cell() {
    // 5000 particles inside one cell: every pair is a neighbour; no cap.
    let x: Vec<SVector<f64, 2>> = (0..5000)
        .map(|k| SVector::from([(k % 71) as f64 * 1e-3, (k / 71) as f64 * 1e-4]))
        .collect();
    let list = list_of(&Serial, &x, 1.0);
    assert!((0..x.len()).all(|i| list.of(i).len() == 5000));
    assert_eq!(list.stats().max, 5000);
}

/// Periodic boxes: the lists equal the brute-force set under the minimum
/// image, `|Domain::displacement(x_i, x_j)|^2 < h^2`, for random points in
/// a box whose axes wrap or not (each periodic axis from 2 h, where the
/// stencil meets a cell twice, to 9.3 h, where the last cell is wider), and
/// again on rayon in the same order.
fn check_periodic<const D: usize>(
    points: &[[f64; D]],
    lengths: [f64; D],
    periodic: [bool; D],
) -> Result<(), TestCaseError> {
    let h = 1.0;
    let lower = SVector::<f64, D>::from_fn(|k, _| -0.5 * lengths[k]);
    let upper = SVector::<f64, D>::from_fn(|k, _| 0.5 * lengths[k]);
    let domain = sph_core::Domain::new(lower, upper, periodic).unwrap();
    // Points in [0, 1) scaled to the box on every axis.
    let x: Vec<SVector<f64, D>> = points
        .iter()
        .map(|p| domain.wrap(&SVector::from_fn(|k, _| lower[k] + p[k] * lengths[k])))
        .collect();
    let mut list = NeighbourList::default();
    build(&Serial, &domain, &x, h, &mut Grid::default(), &mut list);
    for i in 0..x.len() {
        let mut got: Vec<u32> = list.of(i).to_vec();
        got.sort_unstable();
        let want: Vec<u32> = (0..x.len() as u32)
            .filter(|&j| domain.displacement(&x[i], &x[j as usize]).norm_squared() < h * h)
            .collect();
        prop_assert_eq!(&got, &want, "particle {} of {}", i, x.len());
    }
    let mut again = NeighbourList::default();
    build(
        &Rayon::with_threads(3).unwrap(),
        &domain,
        &x,
        h,
        &mut Grid::default(),
        &mut again,
    );
    prop_assert_eq!(&again, &list, "rebuild on rayon gives a different order");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn periodic_neighbours_are_brute_force_2d(
        points in prop::collection::vec(proptest::array::uniform::<_, 2>(0.0..1.0f64), 1..300),
        lengths in proptest::array::uniform::<_, 2>(2.0..9.3f64),
        periodic in proptest::array::uniform::<_, 2>(any::<bool>()),
    ) {
        check_periodic::<2>(&points, lengths, periodic)?;
    }

    #[test]
    fn periodic_neighbours_are_brute_force_3d(
        points in prop::collection::vec(proptest::array::uniform::<_, 3>(0.0..1.0f64), 1..300),
        lengths in proptest::array::uniform::<_, 3>(2.0..6.3f64),
        periodic in proptest::array::uniform::<_, 3>(any::<bool>()),
    ) {
        check_periodic::<3>(&points, lengths, periodic)?;
    }
}

#[test]
fn a_pair_across_the_wrap_is_found() {
    // Two particles 0.2 apart through the wrap of a 3-long periodic axis
    // (2.8 apart in the box), and one 1.4 from both.
    let domain = sph_core::Domain::new(
        SVector::from([0.0, 0.0]),
        SVector::from([3.0, 3.0]),
        [true, false],
    )
    .unwrap();
    let x = vec![
        SVector::from([0.1, 1.0]),
        SVector::from([2.9, 1.0]),
        SVector::from([1.5, 1.0]),
    ];
    let mut list = NeighbourList::default();
    build(&Serial, &domain, &x, 1.0, &mut Grid::default(), &mut list);
    let sorted = |i: usize| {
        let mut v = list.of(i).to_vec();
        v.sort_unstable();
        v
    };
    assert_eq!(sorted(0), [0, 1]);
    assert_eq!(sorted(1), [0, 1]);
    assert_eq!(sorted(2), [2]);
}
