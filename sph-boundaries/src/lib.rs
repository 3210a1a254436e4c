//! How fluid meets walls: boundary models over the SDF geometry of
//! `sph-core`, as pure per-particle functions that every backend calls.
//!
//! - [`Penalty`]: the seed program's penalty force.
//! - [`DensityMap`]: after Koschier & Bender (2017), the wall's share of the
//!   kernel integral as a function of the wall distance, tabulated once.
//! - [`SpaldingFriction`]: Spalding's (1961) law of the wall, the shear
//!   stress of a smooth wall on the fluid beside it.
//! - [`NonPenetrationGuard`]: the last-resort projection back into the fluid.
//! - [`Walls`]: one scene's geometry, model and guard, built from its
//!   [`Boundary`](sph_core::scene::Boundary) table.
#![deny(missing_docs)]

mod koschier2017_density_map;
mod morris1997_no_slip;
mod non_penetration_guard;
mod penalty;
mod spalding1961_wall_friction;
mod wall_terms;
mod walls;

pub use koschier2017_density_map::DensityMap;
pub use morris1997_no_slip::{MORRIS_BETA_MAX, MorrisNoSlip};
pub use non_penetration_guard::NonPenetrationGuard;
pub use penalty::Penalty;
pub use spalding1961_wall_friction::{
    B, KAPPA, NEWTON_ITERATIONS, SpaldingFriction, u_plus, y_plus,
};
pub use wall_terms::{WallTerms, for_each_face, wall_friction, wall_no_slip, wall_terms};
pub use walls::{WallModel, WallSample, Walls};
