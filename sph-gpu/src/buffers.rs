//! The solver's device buffers, labelled, and the lookup the bind groups
//! are built from.

use crate::context::GpuContext;
use crate::layout::Params;
use crate::passes::{Buf, Side};
use crate::status;
use nalgebra::SVector;
use sph_boundaries::{DensityMap, MorrisNoSlip};
use sph_core::SolverError;
use sph_core::model::{Model, SchemeKind};
use sph_core::scene::Particles;
use wgpu::util::DeviceExt;

/// Every buffer of one solver.
pub struct Buffers {
    /// Particles.
    pub n: u32,
    /// Hash table size (a power of two >= 2n).
    pub buckets: u32,
    /// Positions, ping-pong.
    pub pos: [wgpu::Buffer; 2],
    /// Velocities, ping-pong.
    pub vel: [wgpu::Buffer; 2],
    /// Masses.
    pub mass: wgpu::Buffer,
    mass_tmp: wgpu::Buffer,
    /// Original id of each slot.
    pub ids: wgpu::Buffer,
    ids_tmp: wgpu::Buffer,
    /// Densities.
    pub rho: wgpu::Buffer,
    /// Pressures.
    pub prs: wgpu::Buffer,
    rho_next: wgpu::Buffer,
    acc: wgpu::Buffer,
    bucket: wgpu::Buffer,
    /// Bucket counts, then offsets.
    pub counts: wgpu::Buffer,
    /// Scatter cursors.
    pub cursor: wgpu::Buffer,
    sorted: wgpu::Buffer,
    table: wgpu::Buffer,
    /// Status words.
    pub status: wgpu::Buffer,
    /// Step parameters.
    pub params: wgpu::Buffer,
    nbr_count: wgpu::Buffer,
    nbr_list: wgpu::Buffer,
    /// The scheme's carried field (the relaxation's weights).
    pub carried: wgpu::Buffer,
    carried_tmp: wgpu::Buffer,
    /// DFSPH's work arrays (16-byte placeholders for other schemes).
    df: DfsphBuffers,
    /// Particle shifting's shifts and corrections (a placeholder without).
    shift: wgpu::Buffer,
    /// Intervals of the density-map table (1 without a map).
    pub table_intervals: u32,
}

/// DFSPH's per-particle work arrays and the partial sums of its norms.
struct DfsphBuffers {
    diag: wgpu::Buffer,
    source: wgpu::Buffer,
    kappa: wgpu::Buffer,
    prev: wgpu::Buffer,
    residual: wgpu::Buffer,
    ap: wgpu::Buffer,
    wall_grad: wgpu::Buffer,
    partials: wgpu::Buffer,
    best_kr: wgpu::Buffer,
    best_ap: wgpu::Buffer,
}

impl DfsphBuffers {
    /// For `n` particles (placeholders where `n` is 0).
    fn new(device: &wgpu::Device, n: u64) -> Self {
        let groups = n.div_ceil(u64::from(crate::WORKGROUP_SIZE));
        Self {
            diag: zeros(device, "dfsph factors", n * 4),
            source: zeros(device, "dfsph source", n * 4),
            kappa: zeros(device, "dfsph stiffnesses", n * 4),
            prev: zeros(device, "dfsph previous stiffnesses", n * 4),
            residual: zeros(device, "dfsph residual", n * 4),
            ap: zeros(device, "dfsph pressure accelerations", n * 16),
            wall_grad: zeros(device, "dfsph wall gradients", n * 16),
            partials: zeros(device, "partial sums per workgroup", groups * 8),
            best_kr: zeros(device, "dfsph best stiffnesses and residuals", n * 8),
            best_ap: zeros(device, "dfsph best pressure accelerations", n * 16),
        }
    }
}

const STORAGE: wgpu::BufferUsages = wgpu::BufferUsages::STORAGE
    .union(wgpu::BufferUsages::COPY_SRC)
    .union(wgpu::BufferUsages::COPY_DST);

fn zeros(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16),
        usage: STORAGE,
        mapped_at_creation: false,
    })
}

fn init(device: &wgpu::Device, label: &str, bytes: &[u8]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytes,
        usage: STORAGE,
    })
}

/// The largest buffer the device binds, in bytes.
fn max_binding(ctx: &GpuContext) -> u64 {
    let limits = ctx.device.limits();
    limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
}

impl Buffers {
    /// The buffers for `model`'s `particles` (lists empty until
    /// [`resize_lists`](Self::resize_lists)), or a capacity error naming the
    /// most particles the device can hold.
    pub fn new<const D: usize>(
        ctx: &GpuContext,
        model: &Model<f32, D>,
        particles: &Particles<f32, D>,
    ) -> Result<Self, SolverError> {
        let n = particles.positions.len();
        let buckets = (2 * n.max(1)).next_power_of_two();
        let per_particle = 16u64;
        let max = max_binding(ctx);
        if (n as u64) * per_particle > max || (buckets as u64 + 1) * 4 > max {
            return Err(SolverError::Capacity {
                what: "particles on this GPU".into(),
                needed: n as u64,
                limit: max / per_particle,
                hint: format!(
                    "the device binds at most {max} bytes per buffer; use fewer particles or a CPU backend"
                ),
            });
        }
        let device = &ctx.device;
        let vec4 = |v: &[SVector<f32, D>]| -> Vec<[f32; 4]> {
            v.iter()
                .map(|x| std::array::from_fn(|k| if k < D { x[k] } else { 0.0 }))
                .collect()
        };
        let p0 = vec4(&particles.positions);
        let mut v0 = vec4(&particles.velocities);
        // Continuity density is state, in the velocities' w (ping-ponged
        // and reordered with them), from the particles' densities (rho0, or
        // an initial flow's).
        if model.density.continuity.is_some() {
            for (v, rho) in v0.iter_mut().zip(&particles.densities) {
                v[3] = *rho;
            }
        }
        let ids: Vec<u32> = (0..n as u32).collect();
        let (mut table_data, table_intervals): (Vec<[f32; 4]>, u32) =
            match DensityMap::<f64, D>::for_walls(&model.walls)? {
                Some(map) => {
                    let intervals = map.intervals();
                    let data = (0..=intervals)
                        .map(|i| {
                            let (g, s) = map.table_entry(i);
                            let (an, at) = map.moment_entry(i);
                            [g as f32, s as f32, an as f32, at as f32]
                        })
                        .collect();
                    (data, intervals as u32)
                }
                None => (vec![[0.0; 4]; 2], 1),
            };
        // No-slip walls: Morris's wall share S(phi) after the map's samples,
        // on the same resolution (`sph::density_map::no_slip_share`).
        if let Some(no_slip) = MorrisNoSlip::<f64, D>::for_walls(&model.walls)? {
            table_data.extend(
                (0..=table_intervals as usize).map(|k| [no_slip.entry(k) as f32, 0.0, 0.0, 0.0]),
            );
        }
        // The relaxation's weights start at 1: the summed density. DFSPH's
        // stiffnesses start at zero (a cold start), its power iteration's
        // vector from the ids on the first step.
        let fields = model.scheme.carried_fields();
        let carried: Vec<f32> = match model.scheme {
            SchemeKind::Relaxation { .. } => vec![1.0; n],
            SchemeKind::Dfsph(_) => vec![0.0; fields * n],
            SchemeKind::Wcsph => Vec::new(),
        };
        let nb = n as u64;
        let df_n = if matches!(model.scheme, SchemeKind::Dfsph(_)) {
            nb
        } else {
            0
        };
        Ok(Self {
            n: n as u32,
            buckets: buckets as u32,
            pos: [
                init(device, "positions a", bytemuck::cast_slice(&p0)),
                init(device, "positions b", bytemuck::cast_slice(&p0)),
            ],
            vel: [
                init(device, "velocities a", bytemuck::cast_slice(&v0)),
                init(device, "velocities b", bytemuck::cast_slice(&v0)),
            ],
            mass: init(device, "masses", bytemuck::cast_slice(&particles.masses)),
            mass_tmp: zeros(device, "masses in bucket order", nb * 4),
            ids: init(device, "ids", bytemuck::cast_slice(&ids)),
            ids_tmp: zeros(device, "ids in bucket order", nb * 4),
            rho: zeros(device, "densities", nb * 4),
            prs: zeros(device, "pressures", nb * 4),
            rho_next: zeros(device, "densities at the end of the step", nb * 4),
            acc: zeros(device, "accelerations", nb * 16),
            bucket: zeros(device, "bucket of particle", nb * 4),
            counts: zeros(
                device,
                "bucket counts, then offsets",
                (buckets as u64 + 1) * 4,
            ),
            cursor: zeros(device, "scatter cursors", buckets as u64 * 4),
            sorted: zeros(device, "particles by bucket", nb * 4),
            table: init(
                device,
                "density map table",
                bytemuck::cast_slice(&table_data),
            ),
            status: zeros(device, "status", (status::LEN * 4) as u64),
            params: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("step params"),
                size: size_of::<Params>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            nbr_count: zeros(device, "neighbour counts", nb * 4),
            nbr_list: zeros(device, "neighbour lists", 16),
            carried: if carried.is_empty() {
                zeros(device, "carried field", 16)
            } else {
                init(device, "carried field", bytemuck::cast_slice(&carried))
            },
            carried_tmp: zeros(
                device,
                "carried field in bucket order",
                (fields.max(1) as u64 * nb).max(4) * 4,
            ),
            df: DfsphBuffers::new(device, df_n),
            shift: zeros(
                device,
                "shifts and their corrections",
                if model.shifting.is_some() {
                    nb * 32
                } else {
                    16
                },
            ),
            table_intervals,
        })
    }

    /// Makes room for `cap` neighbours per particle; `false` (nothing
    /// changed) where such lists exceed the device's buffer limits.
    pub fn resize_lists(&mut self, ctx: &GpuContext, cap: u32) -> Result<bool, SolverError> {
        let bytes = u64::from(self.n) * u64::from(cap) * 4;
        if bytes > max_binding(ctx) {
            return Ok(false);
        }
        let scope = ctx.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let list = zeros(&ctx.device, "neighbour lists", bytes);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(SolverError::Device(format!(
                "out of device memory for neighbour lists of {cap} entries per particle: {e}"
            )));
        }
        self.nbr_list = list;
        Ok(true)
    }

    /// The buffer bound at `binding` for ping-pong parity `c`.
    pub fn at(&self, binding: u32, c: usize) -> Option<&wgpu::Buffer> {
        Buf::at(binding).map(|b| self.get(b, c))
    }

    /// The buffer `buf` for ping-pong parity `c`.
    pub fn get(&self, buf: Buf, c: usize) -> &wgpu::Buffer {
        let side = |s: Side| if s == Side::Cur { c } else { 1 - c };
        match buf {
            Buf::Params => &self.params,
            Buf::Pos(s) => &self.pos[side(s)],
            Buf::Vel(s) => &self.vel[side(s)],
            Buf::Mass => &self.mass,
            Buf::MassTmp => &self.mass_tmp,
            Buf::Ids => &self.ids,
            Buf::IdsTmp => &self.ids_tmp,
            Buf::Rho => &self.rho,
            Buf::RhoNext => &self.rho_next,
            Buf::Prs => &self.prs,
            Buf::Acc => &self.acc,
            Buf::Bucket => &self.bucket,
            Buf::Counts => &self.counts,
            Buf::Cursor => &self.cursor,
            Buf::Sorted => &self.sorted,
            Buf::Table => &self.table,
            Buf::Status => &self.status,
            Buf::NbrCount => &self.nbr_count,
            Buf::NbrList => &self.nbr_list,
            Buf::Carried => &self.carried,
            Buf::CarriedTmp => &self.carried_tmp,
            Buf::DfDiag => &self.df.diag,
            Buf::DfSource => &self.df.source,
            Buf::DfKappa => &self.df.kappa,
            Buf::DfResidual => &self.df.residual,
            Buf::DfAp => &self.df.ap,
            Buf::DfWallGrad => &self.df.wall_grad,
            Buf::Partials => &self.df.partials,
            Buf::DfPrev => &self.df.prev,
            Buf::Shift => &self.shift,
            Buf::DfBestKr => &self.df.best_kr,
            Buf::DfBestAp => &self.df.best_ap,
        }
    }
}
