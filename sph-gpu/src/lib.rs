//! The wgpu backend for sph.
//!
//! Not built yet: this crate lands with its own issue (wgpu backend). It
//! contains no solver and claims nothing until then.
