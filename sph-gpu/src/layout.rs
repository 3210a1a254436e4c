//! Host-side mirrors of the WGSL uniform structs: `#[repr(C)]`, `Pod`,
//! padded explicitly, sizes asserted at compile time.

use bytemuck::{Pod, Zeroable};

/// Per-dispatch parameters of the step shaders (`struct Params` in WGSL).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Params {
    /// Number of particles.
    pub n: u32,
    /// Hash table size minus one (a power of two minus one).
    pub mask: u32,
    /// Capacity of each particle's neighbour list (lists mode).
    pub cap: u32,
    /// Explicit padding to 16 bytes (uniform alignment).
    pub pad: u32,
}

const _: () = assert!(size_of::<Params>() == 16);

/// The WGSL declaration matching [`Params`].
pub const PARAMS_WGSL: &str = "struct Params { n: u32, mask: u32, cap: u32, pad: u32 }\n";

/// Parameters of one level of the prefix scan (`struct ScanParams`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ScanParams {
    /// Elements at this level.
    pub len: u32,
    /// Workgroups along x of the dispatch (the grid is 2D past 65535).
    pub groups_x: u32,
    /// Explicit padding.
    pub pad: [u32; 2],
}

const _: () = assert!(size_of::<ScanParams>() == 16);

/// The WGSL declaration matching [`ScanParams`].
pub const SCAN_PARAMS_WGSL: &str =
    "struct ScanParams { len: u32, groups_x: u32, pad0: u32, pad1: u32 }\n";
