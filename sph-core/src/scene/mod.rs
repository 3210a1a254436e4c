//! The scene model: everything a run needs, as read from a TOML file.
//!
//! Every enum is a kebab-case string in the file, every table rejects keys it
//! does not know, and [`Scene::validate`] reports every problem at once, each
//! with the path of its field (`fluid[0].spacing: must be > 0, got -0.1`).

mod derived;
mod initial_flow;
mod lattice;
mod load;
mod model;
mod pressure_solver;
mod probe;
mod problems;
mod shifting;
mod validate;

pub use initial_flow::{InitialFlow, TaylorGreen};
pub use lattice::Particles;
pub use probe::{MAX_PROBES, ProbeSpec, valid_probe_name};
pub use shifting::ShiftingSpec;
pub use validate::{MAX_NEIGHBOURS, MAX_PARTICLES};

pub use load::SceneError;
pub use model::{
    Boundary, BoundaryModel, Damping, DensitySpec, DomainSpec, FluidBlock, Guard, Kernels,
    MAX_MOVING_WALLS, MovingWall, Numerics, Output, ParticleVolume, Physics, PressureForm, Scene,
    Time, TimeStep, ViscositySpec, WallFriction, WallLayers,
};
pub use pressure_solver::{LinearSolver, PressureSolver};
pub use problems::{Problem, Problems, short};
