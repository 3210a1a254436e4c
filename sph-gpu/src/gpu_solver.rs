//! `GpuSolver<D>`: the SPH step on the device.

use crate::context::GpuContext;
use crate::layout::Params;
use crate::pipelines::{Binding, compute_pipeline, dispatch_size};
use crate::scan::Scan;
use crate::{WORKGROUP_SIZE, readback, step_wgsl};
use nalgebra::SVector;
use sph_boundaries::{DensityMap, Walls};
use sph_core::kernels::AnyKernel;
use sph_core::scene::{BoundaryModel, Scene, TimeStep};
use sph_core::{NeighbourStats, ParameterError, Snapshot, Solver, SolverError, StepStats};
use std::sync::Arc;
use wgpu::util::DeviceExt;

/// Status words the shaders write each step.
const STATUS_WORDS: usize = 8;
/// `status[1]` when no particle failed.
const NO_FAILURE: u32 = u32::MAX;

/// Which passes a submission runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    /// Grid and densities (the initial state).
    ToDensity,
    /// Grid, densities and forces (CFL: dt is chosen after).
    ToForces,
    /// Integration only.
    Integrate,
    /// The whole step (fixed dt).
    Full,
}

struct Pass {
    pipeline: wgpu::ComputePipeline,
    /// One bind group per parity of the position/velocity ping-pong.
    bind: [wgpu::BindGroup; 2],
}

/// SPH on a GPU through wgpu (f32). Particle state stays on the device; only
/// a few status words come back each step, and `snapshot` reads the state.
///
/// This first version iterates the 3^D neighbouring cells on the fly (no
/// precomputed lists), takes fixed time steps, and keeps particles in
/// scene order (no reordering).
pub struct GpuSolver<const D: usize> {
    ctx: Arc<GpuContext>,
    n: u32,
    pos: [wgpu::Buffer; 2],
    vel: [wgpu::Buffer; 2],
    rho: wgpu::Buffer,
    prs: wgpu::Buffer,
    counts: wgpu::Buffer,
    cursor: wgpu::Buffer,
    status: wgpu::Buffer,
    params: wgpu::Buffer,
    scan: Scan,
    hash: Pass,
    scatter: Pass,
    density: Pass,
    forces: Pass,
    integrate: Pass,
    parity: usize,
    dt: f32,
    mask: u32,
    time: f64,
    stats: StepStats,
    walls: Walls<f64, D>,
    time_step: TimeStep,
    h: f64,
    sound_speed: f64,
    nu: f64,
    _keep: Vec<wgpu::Buffer>,
}

impl<const D: usize> std::fmt::Debug for GpuSolver<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "GpuSolver<{D}>({} particles on {})",
            self.n,
            self.ctx.describe()
        )
    }
}

impl<const D: usize> GpuSolver<D> {
    /// Builds the solver for `scene` on `ctx`.
    pub fn new(scene: &Scene, ctx: Arc<GpuContext>) -> Result<Self, SolverError> {
        sph_core::constants::assert_dimension::<D>();
        scene.validate().map_err(SolverError::InvalidScene)?;
        if scene.dimension != D {
            return Err(ParameterError::plain(
                "dimension",
                &format!("the scene is {}D, the solver {D}D", scene.dimension),
            )
            .into());
        }
        let dt = match scene.time.step {
            TimeStep::Fixed { dt } => dt,
            TimeStep::Cfl { dt_max, .. } => dt_max,
        };
        let walls = Walls::<f64, D>::from_scene(scene)?;
        let particles = scene.particles::<f32, D>();
        let n = particles.positions.len();
        let limits = ctx.device.limits();
        let buckets = (2 * n.max(1)).next_power_of_two();
        let biggest = (buckets as u64 + 1) * 4;
        let per_particle = 16u64;
        let max_binding = limits.max_storage_buffer_binding_size;
        if (n as u64) * per_particle > max_binding || biggest > max_binding {
            return Err(SolverError::Capacity {
                what: "particles on this GPU".into(),
                needed: n as u64,
                limit: max_binding / per_particle.max(8),
                hint: format!(
                    "the device binds at most {max_binding} bytes per buffer; use fewer particles or a CPU backend"
                ),
            });
        }
        let device = &ctx.device;
        // Errors in creating buffers and pipelines come back as errors, not
        // as wgpu's default panic.
        let oom_scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation_scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let storage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST;
        let vec4 = |v: &[SVector<f32, D>]| -> Vec<[f32; 4]> {
            v.iter()
                .map(|x| std::array::from_fn(|k| if k < D { x[k] } else { 0.0 }))
                .collect()
        };
        let init = |label: &str, bytes: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytes,
                usage: storage,
            })
        };
        let zeros = |label: &str, bytes: u64| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes.max(16),
                usage: storage,
                mapped_at_creation: false,
            })
        };
        let p0 = vec4(&particles.positions);
        let v0 = vec4(&particles.velocities);
        let pos = [
            init("positions a", bytemuck::cast_slice(&p0)),
            init("positions b", bytemuck::cast_slice(&p0)),
        ];
        let vel = [
            init("velocities a", bytemuck::cast_slice(&v0)),
            init("velocities b", bytemuck::cast_slice(&v0)),
        ];
        let mass = init("masses", bytemuck::cast_slice(&particles.masses));
        let rho = zeros("densities", n as u64 * 4);
        let prs = zeros("pressures", n as u64 * 4);
        let acc = zeros("accelerations", n as u64 * 16);
        let bucket = zeros("bucket of particle", n as u64 * 4);
        let counts = zeros("bucket counts, then offsets", (buckets as u64 + 1) * 4);
        let cursor = zeros("scatter cursors", buckets as u64 * 4);
        let sorted = zeros("particles by bucket", n as u64 * 4);
        let status = zeros("status", STATUS_WORDS as u64 * 4);
        let table_data: Vec<[f32; 2]> = match scene.boundary.model {
            BoundaryModel::DensityMap { resolution } => {
                let k = AnyKernel::<f64, D>::new(
                    scene.physics.kernels.density,
                    scene.physics.smoothing_length,
                )?;
                let map = DensityMap::<f64, D>::new(&k, scene.physics.rest_density, resolution)?;
                (0..=resolution)
                    .map(|i| {
                        let (g, s) = map.table_entry(i);
                        [g as f32, s as f32]
                    })
                    .collect()
            }
            _ => vec![[0.0, 0.0]; 2],
        };
        let table = init("density map table", bytemuck::cast_slice(&table_data));
        let mask = (buckets - 1) as u32;
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("step params"),
            contents: bytemuck::bytes_of(&Params {
                n: n as u32,
                mask,
                dt: dt as f32,
                pad: 0,
            }),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let make = |name: &str, bindings: &[Binding], buffers: [Vec<&wgpu::Buffer>; 2]| -> Pass {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(step_wgsl::pass::<D>(scene, name).into()),
            });
            let (pipeline, layout) = compute_pipeline(device, &module, "main", bindings);
            let bind = buffers.map(|list| {
                let entries: Vec<wgpu::BindGroupEntry<'_>> = list
                    .iter()
                    .enumerate()
                    .map(|(k, b)| wgpu::BindGroupEntry {
                        binding: k as u32,
                        resource: b.as_entire_binding(),
                    })
                    .collect();
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(name),
                    layout: &layout,
                    entries: &entries,
                })
            });
            Pass { pipeline, bind }
        };
        use Binding::{ReadOnly as R, Storage as S, Uniform as U};
        let hash = make(
            "hash",
            &[U, R, S, S],
            [0, 1].map(|c| vec![&params, &pos[c], &bucket, &counts]),
        );
        let scatter = make(
            "scatter",
            &[U, R, R, S, S],
            [0, 1].map(|_| vec![&params, &bucket, &counts, &cursor, &sorted]),
        );
        let density = make(
            "density",
            &[U, R, R, R, R, R, S, S, S],
            [0, 1].map(|c| {
                vec![
                    &params, &pos[c], &mass, &counts, &sorted, &table, &rho, &prs, &status,
                ]
            }),
        );
        let forces = make(
            "forces",
            &[U, R, R, R, R, R, R, R, R, S, S],
            [0, 1].map(|c| {
                vec![
                    &params, &pos[c], &vel[c], &mass, &rho, &prs, &counts, &sorted, &table, &acc,
                    &status,
                ]
            }),
        );
        let integrate = make(
            "integrate",
            &[U, R, R, R, S, S, S],
            [0, 1].map(|c| {
                vec![
                    &params,
                    &pos[c],
                    &vel[c],
                    &acc,
                    &pos[1 - c],
                    &vel[1 - c],
                    &status,
                ]
            }),
        );
        let scan = Scan::new(&ctx, &counts, buckets as u32 + 1);
        if let Some(e) = pollster::block_on(validation_scope.pop()) {
            return Err(SolverError::Device(format!(
                "the device rejected the solver's buffers or shaders: {e}"
            )));
        }
        if let Some(e) = pollster::block_on(oom_scope.pop()) {
            return Err(SolverError::Device(format!(
                "out of device memory for {n} particles: {e}"
            )));
        }
        let keep = vec![mass, acc, bucket, sorted, table];
        let mut solver = Self {
            ctx,
            n: n as u32,
            pos,
            vel,
            rho,
            prs,
            counts,
            cursor,
            status,
            params,
            scan,
            hash,
            scatter,
            density,
            forces,
            integrate,
            parity: 0,
            dt: dt as f32,
            mask,
            time: 0.0,
            stats: StepStats::default(),
            walls,
            time_step: scene.time.step,
            h: scene.physics.smoothing_length,
            sound_speed: scene.sound_speed(),
            nu: scene.kinematic_viscosity(),
            _keep: keep,
        };
        // Densities of the initial state, so that snapshot 0 has them.
        solver.begin();
        let status = solver.submit(Stage::ToDensity)?;
        solver.stats.neighbours = neighbour_stats(&status, n);
        solver.stats.max_density_error = f64::from(f32::from_bits(status[3]));
        Ok(solver)
    }

    /// Starts a step: this step's parameters, status words reset.
    fn begin(&self) {
        let queue = &self.ctx.queue;
        queue.write_buffer(
            &self.params,
            0,
            bytemuck::bytes_of(&Params {
                n: self.n,
                mask: self.mask,
                dt: self.dt,
                pad: 0,
            }),
        );
        let mut init = [0u32; STATUS_WORDS];
        init[1] = NO_FAILURE;
        init[5] = u32::MAX;
        queue.write_buffer(&self.status, 0, bytemuck::cast_slice(&init));
    }

    /// Records and runs the passes of `stage`; returns the status words.
    fn submit(&self, stage: Stage) -> Result<Vec<u32>, SolverError> {
        let c = self.parity;
        let mut enc = self
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("step"),
            });
        if stage != Stage::Integrate {
            enc.clear_buffer(&self.counts, 0, None);
            enc.clear_buffer(&self.cursor, 0, None);
        }
        let groups = dispatch_size(self.n.div_ceil(WORKGROUP_SIZE));
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("step"),
                timestamp_writes: None,
            });
            let run = |pass: &mut wgpu::ComputePass<'_>, p: &Pass| {
                pass.set_pipeline(&p.pipeline);
                pass.set_bind_group(0, &p.bind[c], &[]);
                pass.dispatch_workgroups(groups.0, groups.1, 1);
            };
            if stage != Stage::Integrate {
                run(&mut pass, &self.hash);
                self.scan.record(&mut pass);
                run(&mut pass, &self.scatter);
                run(&mut pass, &self.density);
            }
            if matches!(stage, Stage::ToForces | Stage::Full) {
                run(&mut pass, &self.forces);
            }
            if matches!(stage, Stage::Integrate | Stage::Full) {
                run(&mut pass, &self.integrate);
            }
        }
        self.ctx.queue.submit([enc.finish()]);
        readback::read::<u32>(&self.ctx, &self.status, (STATUS_WORDS * 4) as u64)
    }

    /// The device this solver runs on.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    fn read_vec(&self, buf: &wgpu::Buffer) -> Result<Vec<SVector<f64, D>>, SolverError> {
        let raw: Vec<[f32; 4]> = readback::read(&self.ctx, buf, u64::from(self.n) * 16)?;
        Ok(raw
            .iter()
            .map(|v| SVector::from_fn(|k, _| f64::from(v[k])))
            .collect())
    }
}

fn neighbour_stats(status: &[u32], n: usize) -> NeighbourStats {
    NeighbourStats {
        min: if n == 0 { 0 } else { status[5] },
        mean: if n == 0 {
            0.0
        } else {
            f64::from(status[6]) / n as f64
        },
        max: status[4],
    }
}

impl<const D: usize> Solver<D> for GpuSolver<D> {
    fn step(&mut self) -> Result<StepStats, SolverError> {
        self.step_limited(None)
    }

    fn step_at_most(&mut self, max_dt: f64) -> Result<StepStats, SolverError> {
        self.step_limited(Some(max_dt))
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn len(&self) -> usize {
        self.n as usize
    }

    fn snapshot(&self) -> Result<Snapshot<D>, SolverError> {
        let c = self.parity;
        let n = u64::from(self.n);
        Ok(Snapshot {
            time: self.time,
            step: self.stats.step,
            ids: (0..self.n).collect(),
            positions: self.read_vec(&self.pos[c])?,
            velocities: self.read_vec(&self.vel[c])?,
            densities: readback::read::<f32>(&self.ctx, &self.rho, n * 4)?
                .into_iter()
                .map(f64::from)
                .collect(),
            pressures: readback::read::<f32>(&self.ctx, &self.prs, n * 4)?
                .into_iter()
                .map(f64::from)
                .collect(),
        })
    }

    fn stats(&self) -> StepStats {
        let outside = self
            .snapshot()
            .map(|s| {
                s.positions
                    .iter()
                    .filter(|x| self.walls.is_outside(x))
                    .count() as u64
            })
            .unwrap_or(0);
        StepStats {
            particles_outside: outside,
            ..self.stats
        }
    }

    fn backend(&self) -> &'static str {
        "gpu"
    }
}

impl<const D: usize> GpuSolver<D> {
    /// One step of at most `max_dt`: the scene's fixed dt, or the CFL step
    /// from the previous step's largest speed and this step's largest
    /// acceleration (read back between the force and integration passes).
    fn step_limited(&mut self, max_dt: Option<f64>) -> Result<StepStats, SolverError> {
        let step = self.stats.step + 1;
        let status = match self.time_step {
            TimeStep::Fixed { dt } => {
                self.dt = max_dt.map_or(dt, |m| m.min(dt)) as f32;
                self.begin();
                self.submit(Stage::Full)?
            }
            TimeStep::Cfl {
                lambda_v,
                lambda_f,
                lambda_nu,
                dt_min,
                dt_max,
            } => {
                self.begin();
                let first = self.submit(Stage::ToForces)?;
                if first[1] == NO_FAILURE {
                    let amax = f64::from(f32::from_bits(first[7]));
                    let cfl = sph_core::cfl_time_step(
                        (lambda_v, lambda_f, lambda_nu),
                        self.h,
                        self.sound_speed,
                        self.stats.max_speed,
                        amax,
                        self.nu,
                    );
                    let dt = sph_core::bounded_cfl_step(cfl, dt_min, dt_max).map_err(|dt| {
                        SolverError::Unstable {
                            step,
                            particle: 0,
                            quantity: "time step (CFL below dt_min)",
                            value: dt,
                        }
                    })?;
                    self.dt = max_dt.map_or(dt, |m| m.min(dt)) as f32;
                    self.ctx.queue.write_buffer(
                        &self.params,
                        0,
                        bytemuck::bytes_of(&Params {
                            n: self.n,
                            mask: self.mask,
                            dt: self.dt,
                            pad: 0,
                        }),
                    );
                    self.submit(Stage::Integrate)?
                } else {
                    first
                }
            }
        };
        if status[1] != NO_FAILURE {
            let quantity = match status[1] % 4 {
                1 => "position",
                2 => "velocity",
                _ => "density",
            };
            return Err(SolverError::Unstable {
                step,
                particle: (status[1] / 4) as usize,
                quantity,
                value: f64::NAN,
            });
        }
        // Commit: the integrated state becomes the current one.
        self.parity = 1 - self.parity;
        let dt = f64::from(self.dt);
        self.time += dt;
        self.stats = StepStats {
            step,
            time: self.time,
            dt,
            dt_min: if step == 1 {
                dt
            } else {
                self.stats.dt_min.min(dt)
            },
            dt_max: if step == 1 {
                dt
            } else {
                self.stats.dt_max.max(dt)
            },
            neighbours: neighbour_stats(&status, self.n as usize),
            max_speed: f64::from(f32::from_bits(status[2])),
            max_density_error: f64::from(f32::from_bits(status[3])),
            mean_density_error: 0.0,
            guard_activations: self.stats.guard_activations + u64::from(status[0]),
            particles_outside: 0,
        };
        Ok(self.stats)
    }
}
