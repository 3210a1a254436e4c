//! Serial and rayon CPU backends for sph.
//!
//! Not built yet: this crate lands with its own issue (CPU backends). It
//! contains no solver and claims nothing until then.
