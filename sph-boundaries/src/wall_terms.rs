//! What the density map's walls do to one particle, over every wall within
//! h: the solid's share of the kernel, its gradient, and the hydrostatic
//! wall pressure's extra force.
//!
//! The planar density map (`DensityMap`) sees one wall. In a corner of a
//! tank two (in 3D up to three) walls are within h, and the nearest alone
//! undercounts the solid: at the corner point itself the solid holds 3/4 of
//! the kernel, one wall gives 1/2. Particles there are too light, too little
//! pressure holds them, and they squeeze out through the corner.
//!
//! The container is seen as faces: a box's 2D planes, the parts of an
//! intersection, and any other shape as the plane of its own distance. For
//! faces that are independent half-spaces, the fluid's share of the kernel
//! is the product of each face's fluid share,
//!
//! `1 - Gamma = prod_k (1 - Gamma(phi_k))`,
//!
//! exact for one wall and, for perpendicular walls, for a separable kernel;
//! for Wendland C2 in 2D it is within 2e-3 of quadrature near a corner
//! (tests/boundary_properties.rs). The hydrostatic terms of the faces
//! (`DensityMap::hydrostatic_acceleration`) add with the overlap of two
//! faces' solids split between them in the same separable approximation:
//! face k's term is weighted by `prod_{l != k} (1 - Gamma_l / 2)`, which is
//! exact where one face is far, and at an edge or in the deep of a wall.

use crate::{DensityMap, MorrisNoSlip, SpaldingFriction};
use nalgebra::SVector;
use sph_core::Real;
use sph_core::geometry::{Sdf, SdfTree};

/// The walls' terms at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallTerms<T, const D: usize> {
    /// The solid's share of the kernel, Gamma.
    pub share: T,
    /// Its gradient with respect to the particle's position.
    pub share_grad: SVector<T, D>,
    /// The hydrostatic wall pressure's acceleration (symmetric form), the
    /// part along the walls' normals.
    pub hydrostatic_normal: SVector<T, D>,
    /// Its part along the walls (buoyancy beside a wall; scaled down near a
    /// free surface by [`Walls`](crate::Walls), where the wall's pressure
    /// above the particle would go negative).
    pub hydrostatic_tangential: SVector<T, D>,
}

/// Calls `f(phi, normal)` for every face of `tree` at `x` (see the module
/// docs): normals point into the fluid.
pub fn for_each_face<T: Real, const D: usize>(
    tree: &SdfTree<T, D>,
    x: &SVector<T, D>,
    f: &mut impl FnMut(T, SVector<T, D>),
) {
    faces(tree, x, None, f);
}

/// [`for_each_face`], with `root` the tree's own distance and gradient at
/// `x` where the caller has it: a shape that is its own face (the root, or
/// the root moved by translations) is then not evaluated again.
fn faces<T: Real, const D: usize>(
    tree: &SdfTree<T, D>,
    x: &SVector<T, D>,
    root: Option<(T, SVector<T, D>)>,
    f: &mut impl FnMut(T, SVector<T, D>),
) {
    match tree {
        SdfTree::InsideBox(b) => {
            let (c, e) = (b.center(), b.half_extents());
            for k in 0..D {
                let mut n = SVector::<T, D>::zeros();
                n[k] = T::one();
                f(x[k] - (c[k] - e[k]), n);
                f((c[k] + e[k]) - x[k], -n);
            }
        }
        SdfTree::Intersection(of) => {
            for t in of {
                faces(t, x, None, f);
            }
        }
        // A translation leaves distance and gradient as they are.
        SdfTree::Translate(offset, inner) => faces(inner, &(x - offset), root, f),
        other => {
            let (phi, grad) = root.unwrap_or_else(|| other.distance_and_gradient(x));
            f(phi, grad);
        }
    }
}

/// The walls' terms at `x` for the container `tree` under `gravity`;
/// `root` is the tree's distance and gradient at `x` (the caller has
/// computed them to see whether any wall is within h).
pub fn wall_terms<T: Real, const D: usize>(
    map: &DensityMap<T, D>,
    tree: &SdfTree<T, D>,
    x: &SVector<T, D>,
    root: (T, SVector<T, D>),
    gravity: &SVector<T, D>,
) -> WallTerms<T, D> {
    let h = map.range();
    // Fluid share F and its gradient, by the product rule over faces; the
    // hydrostatic terms weighted by prod_{l != k} (1 - Gamma_l / 2), formed
    // as P * sum_k J_k / (1 - Gamma_k / 2) with P the product over all.
    let (mut fluid, mut fluid_grad) = (T::one(), SVector::<T, D>::zeros());
    let (mut weight, mut jn, mut jt) = (T::one(), SVector::zeros(), SVector::zeros());
    let half = T::of(0.5);
    faces(tree, x, Some(root), &mut |phi, n| {
        if phi >= h {
            return;
        }
        let gamma = map.volume_fraction(phi);
        let fk = T::one() - gamma;
        let gk = n * (-map.volume_fraction_derivative(phi));
        fluid_grad = fluid_grad * fk + gk * fluid;
        fluid *= fk;
        let wk = T::one() - half * gamma;
        let (a, b) = map.hydrostatic_acceleration(phi, &n, gravity);
        jn += a / wk;
        jt += b / wk;
        weight *= wk;
    });
    WallTerms {
        share: T::one() - fluid,
        share_grad: -fluid_grad,
        hydrostatic_normal: jn * weight,
        hydrostatic_tangential: jt * weight,
    }
}

/// The walls' shear stress as the acceleration of a particle at `x` moving
/// with `v` (`root`: the tree's distance and gradient at `x`), summed over
/// every face within h.
///
/// Face k's kinematic stress `tau_k / rho` ([`SpaldingFriction::stress`],
/// from the particle's distance `phi_k` and its velocity along the face) is
/// spread over the fluid beside the face with the weight
/// `2 |d Gamma / d phi|(phi_k)`: for the continuum map `|d Gamma / d phi|`
/// is the kernel's integral over the plane at `phi_k`, which integrates to
/// 1/2 over the fluid's half-space, so a column of fluid of cross-section A
/// receives the whole force `tau A` (the layered map's slope gives the
/// same to the midpoint rule's error, tests/wall_friction.rs).
pub fn wall_friction<T: Real, const D: usize>(
    map: &DensityMap<T, D>,
    friction: &SpaldingFriction<T>,
    tree: &SdfTree<T, D>,
    x: &SVector<T, D>,
    root: (T, SVector<T, D>),
    v: &SVector<T, D>,
) -> SVector<T, D> {
    let h = map.range();
    let mut a = SVector::<T, D>::zeros();
    faces(tree, x, Some(root), &mut |phi, n| {
        if phi >= h {
            return;
        }
        let u_t = v - n * n.dot(v);
        let weight = T::of(-2.0) * map.volume_fraction_derivative(phi);
        a += friction.stress(phi, &u_t) * weight;
    });
    a
}

/// The walls' share of Morris et al.'s viscosity on a particle at `x` of
/// density `rho` moving with `v` (`root`: the tree's distance and gradient
/// at `x`): [`MorrisNoSlip::share`] times `v` less the face's velocity
/// ([`MorrisNoSlip::wall_velocity`]), summed over every face within h,
/// then [`MorrisNoSlip::acceleration`].
pub fn wall_no_slip<T: Real, const D: usize>(
    no_slip: &MorrisNoSlip<T, D>,
    h: T,
    tree: &SdfTree<T, D>,
    x: &SVector<T, D>,
    root: (T, SVector<T, D>),
    v: &SVector<T, D>,
    rho: T,
) -> SVector<T, D> {
    let mut sum = SVector::<T, D>::zeros();
    faces(tree, x, Some(root), &mut |phi, n| {
        if phi < h {
            sum += (v - no_slip.wall_velocity(&n)) * no_slip.share(phi);
        }
    });
    no_slip.acceleration(&sum, rho)
}
