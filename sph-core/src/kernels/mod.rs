//! Smoothing kernels, normalised per dimension.
//!
//! Each kernel is a small `Copy` value holding its support radius h (no
//! global state). All are written as `W(r) = sigma_D / h^D f(r / h)` with the
//! constants in [`crate::constants`], which keeps them finite for h from 1e-4
//! to 1e4 in `f32` and `f64`: the powers of h are formed once, in `f64`.

mod any_kernel;
mod coefficients;
mod cubic_spline;
mod index_box;
mod kernel;
mod kind;
mod lattice_hessian;
mod lattice_sum;
mod poly6;
mod scale;
mod spiky;
mod viscosity;
mod wendland_c2;

pub use any_kernel::{AnyKernel, AnyLaplacianKernel, KernelVisitor};
pub use coefficients::KernelCoefficients;
pub use cubic_spline::CubicSpline;
pub use kernel::{Kernel, KernelLaplacian};
pub use kind::{KernelFlops, KernelKind};
pub use lattice_hessian::concentration_stiffness;
pub use lattice_sum::lattice_sum;
pub use poly6::Poly6;
pub use spiky::Spiky;
pub use viscosity::Viscosity;
pub use wendland_c2::WendlandC2;
