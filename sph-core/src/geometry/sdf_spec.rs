//! Boundary geometry as written in a scene file.

use super::{Bowl, Capsule, HalfSpace, InsideBox, InsideSphere, SdfTree, SolidBox, Sphere};
use crate::scene::Problems;
use crate::{ParameterError, Real};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// A node of a boundary's SDF tree, as written in a scene file. Vectors have
/// one entry per dimension. Solids (`box`, `sphere`, `capsule`) have fluid
/// outside; containers (`inside-box`, `inside-sphere`, `bowl`) have fluid
/// inside; `union`, `intersection` and `difference` combine fluid domains.
///
/// ```toml
/// [boundary.geometry]
/// type = "difference"
/// from = { type = "inside-box", center = [0.0, 0.5], half_extents = [2.0, 0.5] }
/// subtract = { type = "inside-sphere", center = [0.0, 0.0], radius = 0.2 }
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SdfSpec {
    /// Fluid on the side of the plane through `point` that `normal` points to.
    HalfSpace {
        /// Normal into the fluid (normalised on build; not zero).
        normal: Vec<f64>,
        /// A point on the plane.
        point: Vec<f64>,
    },
    /// A solid axis-aligned box.
    Box {
        /// Centre.
        center: Vec<f64>,
        /// Half-extents, each > 0.
        half_extents: Vec<f64>,
    },
    /// A solid ball.
    Sphere {
        /// Centre.
        center: Vec<f64>,
        /// Radius > 0.
        radius: f64,
    },
    /// A solid capsule around the segment `a`-`b`.
    Capsule {
        /// One end of the axis.
        a: Vec<f64>,
        /// The other end.
        b: Vec<f64>,
        /// Radius > 0.
        radius: f64,
    },
    /// The inside of an axis-aligned box (a tank).
    InsideBox {
        /// Centre.
        center: Vec<f64>,
        /// Half-extents, each > 0.
        half_extents: Vec<f64>,
    },
    /// The inside of a sphere (a circle in 2D).
    InsideSphere {
        /// Centre.
        center: Vec<f64>,
        /// Radius > 0.
        radius: f64,
    },
    /// A half-sphere bowl open upwards (+y); see [`Bowl`].
    Bowl {
        /// Centre of the sphere (the rim plane is at its height).
        center: Vec<f64>,
        /// Radius > 0.
        radius: f64,
    },
    /// Union of fluid domains.
    Union {
        /// At least one shape.
        of: Vec<SdfSpec>,
    },
    /// Intersection of fluid domains.
    Intersection {
        /// At least one shape.
        of: Vec<SdfSpec>,
    },
    /// The fluid domain of `from` less that of `subtract`.
    Difference {
        /// The domain to cut from.
        from: Box<SdfSpec>,
        /// The domain removed.
        subtract: Box<SdfSpec>,
    },
    /// `shape` moved by `offset`.
    Translate {
        /// The displacement.
        offset: Vec<f64>,
        /// The shape moved.
        shape: Box<SdfSpec>,
    },
}

impl SdfSpec {
    /// The number of primitive shapes (leaves) in the tree.
    #[must_use]
    pub fn shapes(&self) -> usize {
        match self {
            SdfSpec::Union { of } | SdfSpec::Intersection { of } => {
                of.iter().map(Self::shapes).sum()
            }
            SdfSpec::Difference { from, subtract } => from.shapes() + subtract.shapes(),
            SdfSpec::Translate { shape, .. } => shape.shapes(),
            _ => 1,
        }
    }

    /// Records every problem of this tree under `path` (for example
    /// `boundary.geometry.from.radius`) for a scene of dimension `dim`.
    pub fn validate(&self, path: &str, dim: usize, problems: &mut Problems) {
        let vec = |p: &mut Problems, name: &str, v: &[f64]| {
            p.vector(&format!("{path}.{name}"), v, dim);
        };
        let pos = |p: &mut Problems, name: &str, v: f64| p.positive(&format!("{path}.{name}"), v);
        match self {
            SdfSpec::HalfSpace { normal, point } => {
                vec(problems, "normal", normal);
                vec(problems, "point", point);
                if normal.len() == dim && normal.iter().all(|x| *x == 0.0) {
                    problems.push(format!("{path}.normal"), "must not be the zero vector");
                }
            }
            SdfSpec::Box {
                center,
                half_extents,
            }
            | SdfSpec::InsideBox {
                center,
                half_extents,
            } => {
                vec(problems, "center", center);
                vec(problems, "half_extents", half_extents);
                for (k, h) in half_extents.iter().enumerate() {
                    pos(problems, &format!("half_extents[{k}]"), *h);
                }
            }
            SdfSpec::Sphere { center, radius }
            | SdfSpec::InsideSphere { center, radius }
            | SdfSpec::Bowl { center, radius } => {
                vec(problems, "center", center);
                pos(problems, "radius", *radius);
            }
            SdfSpec::Capsule { a, b, radius } => {
                vec(problems, "a", a);
                vec(problems, "b", b);
                pos(problems, "radius", *radius);
            }
            SdfSpec::Union { of } | SdfSpec::Intersection { of } => {
                if of.is_empty() {
                    problems.push(format!("{path}.of"), "must list at least one shape");
                }
                for (k, s) in of.iter().enumerate() {
                    s.validate(&format!("{path}.of[{k}]"), dim, problems);
                }
            }
            SdfSpec::Difference { from, subtract } => {
                from.validate(&format!("{path}.from"), dim, problems);
                subtract.validate(&format!("{path}.subtract"), dim, problems);
            }
            SdfSpec::Translate { offset, shape } => {
                vec(problems, "offset", offset);
                shape.validate(&format!("{path}.shape"), dim, problems);
            }
        }
    }

    /// Builds the tree in precision `T` and dimension `D`. Run
    /// [`validate`](Self::validate) first for messages with full paths; this
    /// reports the first problem only.
    pub fn build<T: Real, const D: usize>(&self) -> Result<SdfTree<T, D>, ParameterError> {
        Ok(match self {
            SdfSpec::HalfSpace { normal, point } => SdfTree::HalfSpace(HalfSpace::new(
                vector("normal", normal)?,
                vector("point", point)?,
            )?),
            SdfSpec::Box {
                center,
                half_extents,
            } => SdfTree::SolidBox(SolidBox::new(
                vector("center", center)?,
                vector("half_extents", half_extents)?,
            )?),
            SdfSpec::Sphere { center, radius } => {
                SdfTree::Sphere(Sphere::new(vector("center", center)?, T::of(*radius))?)
            }
            SdfSpec::Capsule { a, b, radius } => SdfTree::Capsule(Capsule::new(
                vector("a", a)?,
                vector("b", b)?,
                T::of(*radius),
            )?),
            SdfSpec::InsideBox {
                center,
                half_extents,
            } => SdfTree::InsideBox(InsideBox::new(
                vector("center", center)?,
                vector("half_extents", half_extents)?,
            )?),
            SdfSpec::InsideSphere { center, radius } => SdfTree::InsideSphere(InsideSphere::new(
                vector("center", center)?,
                T::of(*radius),
            )?),
            SdfSpec::Bowl { center, radius } => {
                SdfTree::Bowl(Bowl::new(vector("center", center)?, T::of(*radius))?)
            }
            SdfSpec::Union { of } => SdfTree::Union(build_all(of)?),
            SdfSpec::Intersection { of } => SdfTree::Intersection(build_all(of)?),
            SdfSpec::Difference { from, subtract } => {
                SdfTree::Difference(Box::new(from.build()?), Box::new(subtract.build()?))
            }
            SdfSpec::Translate { offset, shape } => {
                SdfTree::Translate(vector("offset", offset)?, Box::new(shape.build()?))
            }
        })
    }
}

fn build_all<T: Real, const D: usize>(
    of: &[SdfSpec],
) -> Result<Vec<SdfTree<T, D>>, ParameterError> {
    if of.is_empty() {
        return Err(ParameterError::plain("of", "must list at least one shape"));
    }
    of.iter().map(SdfSpec::build).collect()
}

/// A scene vector as an `SVector`, or an error if its length is not `D` or
/// an entry is not finite.
pub(crate) fn vector<T: Real, const D: usize>(
    name: &str,
    v: &[f64],
) -> Result<SVector<T, D>, ParameterError> {
    if v.len() != D {
        return Err(ParameterError::plain(
            name,
            &format!("must have {D} entries for a {D}D scene, got {}", v.len()),
        ));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(ParameterError::new(name, "entries must be finite", *x));
    }
    Ok(SVector::from_fn(|k, _| T::of(v[k])))
}
