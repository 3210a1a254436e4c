//! Signed-distance geometry for boundaries.
//!
//! Sign convention, everywhere in sph: the distance is **positive inside the
//! fluid's domain, zero on the wall and negative inside the solid**, so the
//! gradient points into the fluid. A [`Sphere`] is therefore a solid ball
//! (fluid outside it) and an [`InsideSphere`] a spherical container.

mod bowl;
mod capsule;
mod containers;
mod csg;
mod half_space;
mod sdf;
mod sdf_spec;
mod sdf_tree;
mod solid_box;
mod sphere;

pub use bowl::Bowl;
pub use capsule::Capsule;
pub use containers::{InsideBox, InsideSphere};
pub use csg::{Eval, difference, intersection, union};
pub use half_space::HalfSpace;
pub use sdf::Sdf;
pub use sdf_spec::SdfSpec;
pub use sdf_tree::SdfTree;
pub use solid_box::SolidBox;
pub use sphere::Sphere;

use crate::Real;
use nalgebra::SVector;

/// Unit vector along axis `k`.
#[inline]
pub(crate) fn axis<T: Real, const D: usize>(k: usize) -> SVector<T, D> {
    let mut e = SVector::zeros();
    e[k] = T::one();
    e
}

/// `v / |v|`, or `fallback` when v is zero (a point on a medial axis, where
/// any unit vector is as good as another but NaN is not).
#[inline]
pub(crate) fn unit_or<T: Real, const D: usize>(
    v: SVector<T, D>,
    fallback: SVector<T, D>,
) -> SVector<T, D> {
    let n = v.norm();
    if n > T::zero() { v / n } else { fallback }
}
