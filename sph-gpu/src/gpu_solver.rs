//! `GpuSolver<D>`: the SPH step on the device.

use crate::buffers::Buffers;
use crate::context::GpuContext;
use crate::layout::Params;
use crate::passes::{self, Buf, NeighbourMode, Pass};
use crate::pipelines::{compute_pipeline, dispatch_size};
use crate::scan::Scan;
use crate::status::{self as st, f32_at, u64_at};
use crate::{WORKGROUP_SIZE, readback, step_wgsl};
use nalgebra::SVector;
use sph_boundaries::Walls;
use sph_core::scene::Scene;
use sph_core::{NeighbourStats, ParameterError, Snapshot, Solver, SolverError, StepStats};
use std::sync::Arc;

/// A pass's pipeline and its bind groups, one per parity of the
/// position/velocity ping-pong.
struct Prepared {
    pass: Pass,
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    bind: Option<[wgpu::BindGroup; 2]>,
}

/// What one submitted batch of steps did.
struct Batch {
    words: Vec<u32>,
    steps: u64,
    halt: u32,
}

/// SPH on a GPU through wgpu (f32).
///
/// The whole step runs on the device: hashing with `atomicAdd` counts, a
/// multi-level scan, scatter into bucket order, periodic reordering of the
/// particle arrays into that order, neighbour lists (or the 3^D cells on the
/// fly, [`NeighbourMode`]), density, forces, the CFL step and integration.
/// Steps are submitted in batches of up to 64 with one readback of a few
/// hundred status bytes per batch; `snapshot` reads the state, in original
/// particle order.
///
/// Neighbour lists have one capacity for all particles, taken from the last
/// maximum with a margin. A step whose lists overflow stops the batch before
/// it integrates, the lists grow, and the step is taken again: lists are
/// never truncated. Where lists of the needed size exceed the device's
/// buffer limits, the solver falls back to on-the-fly neighbours.
pub struct GpuSolver<const D: usize> {
    ctx: Arc<GpuContext>,
    scene: Scene,
    n: u32,
    mask: u32,
    mode: NeighbourMode,
    cap: u32,
    regrows: u64,
    bufs: Buffers,
    passes: Vec<Prepared>,
    scan: Scan,
    parity: usize,
    time: f64,
    stats: StepStats,
    speed_bits: u32,
    walls: Walls<f64, D>,
}

impl<const D: usize> std::fmt::Debug for GpuSolver<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "GpuSolver<{D}>({} particles on {}, {:?} neighbours)",
            self.n,
            self.ctx.describe(),
            self.mode
        )
    }
}

/// The list capacity for a largest neighbour count of `max`.
fn capacity_for(max: u32) -> u32 {
    max + max / 4 + 4
}

impl<const D: usize> GpuSolver<D> {
    /// Builds the solver for `scene` on `ctx`, with the default
    /// [`NeighbourMode`].
    pub fn new(scene: &Scene, ctx: Arc<GpuContext>) -> Result<Self, SolverError> {
        Self::with_mode(scene, ctx, NeighbourMode::default())
    }

    /// Builds the solver for `scene` on `ctx`, finding neighbours by `mode`.
    pub fn with_mode(
        scene: &Scene,
        ctx: Arc<GpuContext>,
        mode: NeighbourMode,
    ) -> Result<Self, SolverError> {
        sph_core::constants::assert_dimension::<D>();
        scene.validate().map_err(SolverError::InvalidScene)?;
        if scene.dimension != D {
            return Err(ParameterError::plain(
                "dimension",
                &format!("the scene is {}D, the solver {D}D", scene.dimension),
            )
            .into());
        }
        let walls = Walls::<f64, D>::from_scene(scene)?;
        let device = &ctx.device;
        // Errors in creating buffers and pipelines come back as errors, not
        // as wgpu's default panic.
        let oom_scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation_scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let bufs = Buffers::new::<D>(&ctx, scene)?;
        let n = bufs.n;
        let mask = bufs.buckets - 1;
        let scan = Scan::new(&ctx, &bufs.counts, bufs.buckets + 1);
        let mut solver = Self {
            ctx: ctx.clone(),
            scene: scene.clone(),
            n,
            mask,
            mode,
            cap: 0,
            regrows: 0,
            bufs,
            passes: Vec::new(),
            scan,
            parity: 0,
            time: 0.0,
            stats: StepStats::default(),
            speed_bits: 0,
            walls,
        };
        solver.prepare_passes();
        solver.write_params();
        solver.bind();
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
        // Densities (and the neighbour lists' size) of the initial state, so
        // that snapshot 0 has them.
        loop {
            let batch = solver.submit_initial()?;
            if solver.mode == NeighbourMode::Lists && batch.words[st::NBR_MAX] > solver.cap {
                solver.grow(batch.words[st::NBR_MAX])?;
                continue;
            }
            solver.stats.neighbours = neighbour_stats(&batch.words, n as usize);
            solver.stats.max_density_error = f64::from(f32_at(&batch.words, st::MAX_DENSITY_ERR));
            solver.stats.mean_density_error = mean_density_error(&batch.words, n as usize);
            break;
        }
        Ok(solver)
    }

    /// The device this solver runs on.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// How neighbours are found (lists may have fallen back to on the fly
    /// where they did not fit the device).
    pub fn neighbour_mode(&self) -> NeighbourMode {
        self.mode
    }

    /// Entries per particle the neighbour lists hold now (0 on the fly).
    pub fn neighbour_capacity(&self) -> u32 {
        self.cap
    }

    /// How many times the neighbour lists overflowed and were regrown (each
    /// time the overflowing step was taken again).
    pub fn regrows(&self) -> u64 {
        self.regrows
    }

    /// Compiles the pipelines of the current mode.
    fn prepare_passes(&mut self) {
        let device = &self.ctx.device;
        self.passes = Pass::ALL
            .iter()
            .filter(|&&p| p != Pass::Neighbours || self.mode == NeighbourMode::Lists)
            .filter(|&&p| p != Pass::Continuity || !self.scene.physics.density.is_summation())
            .map(|&pass| {
                let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(pass.name()),
                    source: wgpu::ShaderSource::Wgsl(
                        step_wgsl::pass::<D>(&self.scene, pass, self.mode).into(),
                    ),
                });
                let kinds: Vec<_> = passes::bindings(pass, self.mode)
                    .iter()
                    .map(|b| b.kind)
                    .collect();
                let (pipeline, layout) = compute_pipeline(device, &module, "main", &kinds);
                Prepared {
                    pass,
                    pipeline,
                    layout,
                    bind: None,
                }
            })
            .collect();
    }

    /// (Re)creates every bind group from the current buffers.
    fn bind(&mut self) {
        let device = &self.ctx.device;
        for p in &mut self.passes {
            let binds = passes::bindings(p.pass, self.mode);
            p.bind = Some([0, 1].map(|c| {
                let entries: Vec<wgpu::BindGroupEntry<'_>> = binds
                    .iter()
                    .enumerate()
                    .map(|(k, b)| wgpu::BindGroupEntry {
                        binding: k as u32,
                        resource: self.bufs.get(b.buf, c).as_entire_binding(),
                    })
                    .collect();
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(p.pass.name()),
                    layout: &p.layout,
                    entries: &entries,
                })
            }));
        }
    }

    fn write_params(&self) {
        self.ctx.queue.write_buffer(
            &self.bufs.params,
            0,
            bytemuck::bytes_of(&Params {
                n: self.n,
                mask: self.mask,
                cap: if self.mode == NeighbourMode::Lists {
                    self.cap
                } else {
                    u32::MAX
                },
                pad: 0,
            }),
        );
    }

    /// Lists with room for `max` neighbours (and a margin), or on-the-fly
    /// neighbours where such lists exceed the device's limits.
    fn grow(&mut self, max: u32) -> Result<(), SolverError> {
        let cap = capacity_for(max);
        if self.bufs.resize_lists(&self.ctx, cap)? {
            self.cap = cap;
        } else {
            self.mode = NeighbourMode::OnTheFly;
            self.cap = 0;
            self.prepare_passes();
        }
        self.write_params();
        self.bind();
        Ok(())
    }

    /// Records `pass` into `cpass` with the bind group of parity `c`.
    fn record(&self, cpass: &mut wgpu::ComputePass<'_>, pass: Pass, c: usize) {
        let Some(p) = self.passes.iter().find(|p| p.pass == pass) else {
            return;
        };
        let Some(bind) = &p.bind else {
            return;
        };
        cpass.set_pipeline(&p.pipeline);
        cpass.set_bind_group(0, &bind[c], &[]);
        if pass.single() {
            cpass.dispatch_workgroups(1, 1, 1);
        } else {
            let (x, y) = dispatch_size(self.n.div_ceil(WORKGROUP_SIZE));
            cpass.dispatch_workgroups(x, y, 1);
        }
    }

    /// Records the grid and density passes (and, for a whole step, the rest)
    /// of one step starting from parity `c`; `reorder` permutes the state
    /// into bucket order first.
    fn record_step(&self, enc: &mut wgpu::CommandEncoder, c: usize, whole: bool, reorder: bool) {
        enc.clear_buffer(&self.bufs.counts, 0, None);
        enc.clear_buffer(&self.bufs.cursor, 0, None);
        let mut cpass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("step"),
            timestamp_writes: None,
        });
        self.record(&mut cpass, Pass::Begin, c);
        self.record(&mut cpass, Pass::Hash, c);
        self.scan.record(&mut cpass);
        self.record(&mut cpass, Pass::Scatter, c);
        if reorder {
            self.record(&mut cpass, Pass::Reorder, c);
            self.record(&mut cpass, Pass::Commit, c);
        }
        if self.mode == NeighbourMode::Lists {
            self.record(&mut cpass, Pass::Neighbours, c);
        }
        self.record(&mut cpass, Pass::Density, c);
        if whole {
            for pass in [
                Pass::Forces,
                Pass::Control,
                Pass::Continuity,
                Pass::Integrate,
                Pass::End,
            ] {
                self.record(&mut cpass, pass, c);
            }
        }
    }

    /// Runs the grid and density of the current state (no step).
    fn submit_initial(&self) -> Result<Batch, SolverError> {
        self.ctx.queue.write_buffer(
            &self.bufs.status,
            0,
            bytemuck::cast_slice(&st::initial(f32::INFINITY, 0, 0.0)),
        );
        let mut enc = self.encoder();
        self.record_step(&mut enc, self.parity, false, false);
        self.finish(enc)
    }

    /// Runs up to `k` (<= MAX_BATCH) steps, the batch stopping when a step
    /// has taken `remaining` simulated time.
    fn submit_steps(&self, k: u64, remaining: f32) -> Result<Batch, SolverError> {
        self.ctx.queue.write_buffer(
            &self.bufs.status,
            0,
            bytemuck::cast_slice(&st::initial(
                remaining,
                self.speed_bits,
                self.scene
                    .physics
                    .damping
                    .map_or(0.0, |d| (d.until - self.time) as f32),
            )),
        );
        let every = self.scene.numerics.reorder_every.max(1);
        let mut enc = self.encoder();
        for s in 0..k {
            let global = self.stats.step + s + 1;
            let c = (self.parity + s as usize) % 2;
            self.record_step(&mut enc, c, true, global.is_multiple_of(every));
        }
        self.finish(enc)
    }

    fn encoder(&self) -> wgpu::CommandEncoder {
        self.ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("steps"),
            })
    }

    fn finish(&self, enc: wgpu::CommandEncoder) -> Result<Batch, SolverError> {
        self.ctx.queue.submit([enc.finish()]);
        let words = readback::read::<u32>(&self.ctx, &self.bufs.status, (st::LEN * 4) as u64)?;
        Ok(Batch {
            steps: u64::from(words[st::STEPS]),
            halt: words[st::HALT],
            words,
        })
    }

    /// Takes up to `steps` steps, stopping on landing at `until`.
    fn run(&mut self, mut steps: u64, until: Option<f64>) -> Result<StepStats, SolverError> {
        while steps > 0 {
            let remaining = match until {
                Some(t) => {
                    let left = t - self.time;
                    if left <= 1e-6 * self.stats.dt.max(f64::MIN_POSITIVE) {
                        break;
                    }
                    left as f32
                }
                None => f32::INFINITY,
            };
            let k = steps.min(st::MAX_BATCH as u64);
            let batch = self.submit_steps(k, remaining)?;
            self.commit(&batch);
            steps -= batch.steps;
            match batch.halt {
                0 => {}
                st::HALT_LANDED => {
                    if let Some(t) = until {
                        self.time = t;
                        self.stats.time = t;
                    }
                    break;
                }
                st::HALT_OVERFLOW => {
                    self.regrows += 1;
                    self.grow(batch.words[st::NBR_MAX])?;
                }
                st::HALT_DT => {
                    return Err(SolverError::Unstable {
                        step: self.stats.step + 1,
                        particle: 0,
                        quantity: "time step (CFL below dt_min)",
                        value: f64::from(f32_at(&batch.words, st::FAILED_DT)),
                    });
                }
                _ => return Err(self.failure(&batch)),
            }
        }
        if self.mode == NeighbourMode::Lists {
            let max = self.stats.neighbours.max;
            if capacity_for(max) < self.cap / 2 && self.cap > 16 {
                self.grow(max)?;
            }
        }
        Ok(self.stats)
    }

    /// Books the completed steps of `batch`: parity, time, statistics.
    fn commit(&mut self, batch: &Batch) {
        let w = &batch.words;
        let done = batch.steps as usize;
        self.parity = (self.parity + done) % 2;
        let halted_in_step = batch.halt != 0 && batch.halt != st::HALT_LANDED;
        // The last completed step's largest speed (a halted step's `begin`
        // moved it to PREV_SPEED).
        self.speed_bits = if halted_in_step {
            w[st::PREV_SPEED]
        } else {
            w[st::MAX_SPEED]
        };
        if done == 0 {
            return;
        }
        let dts: Vec<f64> = w[st::WORDS..st::WORDS + done]
            .iter()
            .map(|&b| f64::from(f32::from_bits(b)))
            .collect();
        let first = self.stats.step == 0;
        let lo = dts.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = dts.iter().copied().fold(0.0, f64::max);
        self.time += dts.iter().sum::<f64>();
        let n = self.n as usize;
        self.stats = StepStats {
            step: self.stats.step + batch.steps,
            time: self.time,
            dt: dts[done - 1],
            dt_min: if first { lo } else { self.stats.dt_min.min(lo) },
            dt_max: if first { hi } else { self.stats.dt_max.max(hi) },
            neighbours: if halted_in_step {
                self.stats.neighbours
            } else {
                neighbour_stats(w, n)
            },
            max_speed: f64::from(f32::from_bits(self.speed_bits)),
            max_density_error: if halted_in_step {
                self.stats.max_density_error
            } else {
                f64::from(f32_at(w, st::MAX_DENSITY_ERR))
            },
            mean_density_error: if halted_in_step {
                self.stats.mean_density_error
            } else {
                mean_density_error(w, n)
            },
            guard_activations: self.stats.guard_activations + u64::from(w[st::GUARD]),
            particles_outside: 0,
            iterations: 0,
        };
    }

    /// The error of a batch that stopped on a failing particle.
    fn failure(&self, batch: &Batch) -> SolverError {
        let code = batch.words[st::FAIL];
        let slot = (code / 4) as usize;
        let particle = readback::read::<u32>(&self.ctx, &self.bufs.ids, u64::from(self.n) * 4)
            .ok()
            .and_then(|ids| ids.get(slot).copied())
            .map_or(slot, |id| id as usize);
        SolverError::Unstable {
            step: self.stats.step + 1,
            particle,
            quantity: match code % 4 {
                1 => "position",
                2 => "velocity",
                _ => "density",
            },
            value: f64::NAN,
        }
    }

    /// The neighbours of every particle (itself included), by original id,
    /// each list sorted: the lists the density and force passes read.
    /// Lists mode only (`Unsupported` on the fly, where none are stored).
    pub fn neighbour_sets(&self) -> Result<Vec<Vec<u32>>, SolverError> {
        if self.mode != NeighbourMode::Lists {
            return Err(SolverError::Unsupported(
                "neighbour sets: on-the-fly neighbours are not stored".into(),
            ));
        }
        let n = u64::from(self.n);
        let ids = readback::read::<u32>(&self.ctx, &self.bufs.ids, n * 4)?;
        let count = readback::read::<u32>(&self.ctx, self.bufs.get(Buf::NbrCount, 0), n * 4)?;
        let list = readback::read::<u32>(
            &self.ctx,
            self.bufs.get(Buf::NbrList, 0),
            n * u64::from(self.cap) * 4,
        )?;
        let mut sets = vec![Vec::new(); self.n as usize];
        for (slot, &id) in ids.iter().enumerate() {
            let k = count[slot].min(self.cap) as usize;
            let mut set: Vec<u32> = (0..k)
                .map(|e| ids[list[e * self.n as usize + slot] as usize])
                .collect();
            set.sort_unstable();
            sets[id as usize] = set;
        }
        Ok(sets)
    }

    fn read_vec(&self, buf: &wgpu::Buffer) -> Result<Vec<SVector<f64, D>>, SolverError> {
        let raw: Vec<[f32; 4]> = readback::read(&self.ctx, buf, u64::from(self.n) * 16)?;
        Ok(raw
            .iter()
            .map(|v| SVector::from_fn(|k, _| f64::from(v[k])))
            .collect())
    }
}

fn neighbour_stats(w: &[u32], n: usize) -> NeighbourStats {
    if n == 0 {
        return NeighbourStats::default();
    }
    NeighbourStats {
        min: w[st::NBR_MIN],
        mean: u64_at(w, st::NBR_SUM) as f64 / n as f64,
        max: w[st::NBR_MAX],
    }
}

fn mean_density_error(w: &[u32], n: usize) -> f64 {
    if n == 0 {
        0.0
    } else {
        u64_at(w, st::DERR_SUM) as f64 / st::DERR_SCALE / n as f64
    }
}

/// `values` (in slot order) rearranged into id order.
fn by_id<T: Copy>(ids: &[u32], values: &[T]) -> Vec<T> {
    let mut out = values.to_vec();
    for (slot, &id) in ids.iter().enumerate() {
        out[id as usize] = values[slot];
    }
    out
}

impl<const D: usize> Solver<D> for GpuSolver<D> {
    fn step(&mut self) -> Result<StepStats, SolverError> {
        self.run(1, None)
    }

    fn step_at_most(&mut self, max_dt: f64) -> Result<StepStats, SolverError> {
        self.run(1, Some(self.time + max_dt))
    }

    fn advance_to(&mut self, t: f64) -> Result<StepStats, SolverError> {
        self.run(u64::MAX, Some(t))
    }

    fn steps(&mut self, steps: u64, until: Option<f64>) -> Result<StepStats, SolverError> {
        self.run(steps, until)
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
        let ids = readback::read::<u32>(&self.ctx, &self.bufs.ids, n * 4)?;
        let scalars = |buf: &wgpu::Buffer| -> Result<Vec<f64>, SolverError> {
            let v: Vec<f64> = readback::read::<f32>(&self.ctx, buf, n * 4)?
                .into_iter()
                .map(f64::from)
                .collect();
            Ok(by_id(&ids, &v))
        };
        Ok(Snapshot {
            time: self.time,
            step: self.stats.step,
            ids: (0..self.n).collect(),
            positions: by_id(&ids, &self.read_vec(&self.bufs.pos[c])?),
            velocities: by_id(&ids, &self.read_vec(&self.bufs.vel[c])?),
            densities: scalars(&self.bufs.rho)?,
            pressures: scalars(&self.bufs.prs)?,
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
