//! The `sph` command line.
//!
//! Not built yet: the binary lands with its own issue (command line). Until
//! then this crate holds no code and claims nothing.
