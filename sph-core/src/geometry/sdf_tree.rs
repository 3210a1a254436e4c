//! A built boundary geometry: primitives combined by CSG.

use super::{
    Bowl, Capsule, Eval, HalfSpace, InsideBox, InsideSphere, Sdf, SolidBox, Sphere, difference,
    intersection, union,
};
use crate::Real;
use nalgebra::SVector;

/// A boundary geometry built from an [`SdfSpec`](super::SdfSpec): a tree of
/// primitives and CSG operations, evaluated on the CPU here and emitted as
/// WGSL by the GPU backend from the same tree.
///
/// # Example
/// ```
/// use sph_core::geometry::{Sdf, SdfSpec};
/// use nalgebra::Vector2;
/// let spec: SdfSpec = toml::from_str(r#"
///     type = "difference"
///     from = { type = "inside-box", center = [0.0, 0.0], half_extents = [1.0, 1.0] }
///     subtract = { type = "inside-sphere", center = [0.0, 0.0], radius = 0.5 }
/// "#).unwrap();
/// let tank = spec.build::<f64, 2>().unwrap();
/// assert!(tank.distance(&Vector2::new(0.8, 0.0)) > 0.0); // in the box, outside the hole
/// assert!(tank.distance(&Vector2::new(0.1, 0.0)) < 0.0); // in the removed disc
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum SdfTree<T: Real, const D: usize> {
    /// See [`HalfSpace`].
    HalfSpace(HalfSpace<T, D>),
    /// See [`SolidBox`].
    SolidBox(SolidBox<T, D>),
    /// See [`Sphere`].
    Sphere(Sphere<T, D>),
    /// See [`Capsule`].
    Capsule(Capsule<T, D>),
    /// See [`InsideBox`].
    InsideBox(InsideBox<T, D>),
    /// See [`InsideSphere`].
    InsideSphere(InsideSphere<T, D>),
    /// See [`Bowl`].
    Bowl(Bowl<T, D>),
    /// Union of fluid domains (non-empty).
    Union(Vec<SdfTree<T, D>>),
    /// Intersection of fluid domains (non-empty).
    Intersection(Vec<SdfTree<T, D>>),
    /// First domain less the second.
    Difference(Box<SdfTree<T, D>>, Box<SdfTree<T, D>>),
    /// A shape moved by the offset.
    Translate(SVector<T, D>, Box<SdfTree<T, D>>),
}

impl<T: Real, const D: usize> SdfTree<T, D> {
    fn fold(
        of: &[SdfTree<T, D>],
        p: &SVector<T, D>,
        op: fn(Eval<T, D>, Eval<T, D>) -> Eval<T, D>,
    ) -> Eval<T, D> {
        let mut it = of.iter();
        let first = it.next().map_or((T::zero(), SVector::zeros()), |s| {
            s.distance_and_gradient(p)
        });
        it.fold(first, |acc, s| op(acc, s.distance_and_gradient(p)))
    }
}

impl<T: Real, const D: usize> Sdf<T, D> for SdfTree<T, D> {
    #[inline]
    fn distance(&self, p: &SVector<T, D>) -> T {
        self.distance_and_gradient(p).0
    }

    #[inline]
    fn gradient(&self, p: &SVector<T, D>) -> SVector<T, D> {
        self.distance_and_gradient(p).1
    }

    fn distance_and_gradient(&self, p: &SVector<T, D>) -> (T, SVector<T, D>) {
        match self {
            SdfTree::HalfSpace(s) => s.distance_and_gradient(p),
            SdfTree::SolidBox(s) => s.distance_and_gradient(p),
            SdfTree::Sphere(s) => s.distance_and_gradient(p),
            SdfTree::Capsule(s) => s.distance_and_gradient(p),
            SdfTree::InsideBox(s) => s.distance_and_gradient(p),
            SdfTree::InsideSphere(s) => s.distance_and_gradient(p),
            SdfTree::Bowl(s) => s.distance_and_gradient(p),
            SdfTree::Union(of) => Self::fold(of, p, union),
            SdfTree::Intersection(of) => Self::fold(of, p, intersection),
            SdfTree::Difference(a, b) => {
                difference(a.distance_and_gradient(p), b.distance_and_gradient(p))
            }
            SdfTree::Translate(t, s) => s.distance_and_gradient(&(p - t)),
        }
    }

    fn is_exact(&self) -> bool {
        match self {
            SdfTree::Union(of) | SdfTree::Intersection(of) => {
                of.len() == 1 && of.iter().all(Sdf::is_exact)
            }
            SdfTree::Difference(..) => false,
            SdfTree::Translate(_, s) => s.is_exact(),
            _ => true,
        }
    }
}
