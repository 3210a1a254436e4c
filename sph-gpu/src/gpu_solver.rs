//! `GpuSolver<D>`: the SPH step on the device.

use crate::buffers::Buffers;
use crate::context::GpuContext;
use crate::layout::Params;
use crate::passes::{Buf, NeighbourMode, Pass};
use crate::pipelines::{Compiled, dispatch_size};
use crate::probes::GpuProbes;
use crate::scan::Scan;
use crate::scheme::{self, GpuScheme, PassNode};
use crate::shaders::{ShaderDefs, ShaderLibrary};
use crate::status::{self as st, f32_at, u64_at};
use crate::{WORKGROUP_SIZE, readback};
use nalgebra::SVector;
use sph_core::geometry::Sdf;
use sph_core::model::{Model, SchemeKind, Setup};
use sph_core::probes::ProbeReading;
use sph_core::scene::Scene;
use sph_core::{
    NeighbourStats, Snapshot, SolveStats, Solver, SolverError, SolverState, StepStats, has_landed,
};
use std::sync::Arc;

/// A pass's pipeline and its bind groups, one per parity of the
/// position/velocity ping-pong.
struct Prepared {
    pass: Pass,
    compiled: Compiled,
    bind: Option<[wgpu::BindGroup; 2]>,
}

/// What one submitted batch of steps did.
struct Batch {
    words: Vec<u32>,
    steps: u64,
    halt: u32,
}

/// The most dispatches one submission records (a scheme with long
/// iterated groups takes fewer steps per batch).
const MAX_DISPATCHES: usize = 8192;

/// SPH on a GPU through wgpu (f32).
///
/// Built from the resolved model ([`Setup`]); a step runs the model's
/// scheme ([`scheme`](crate::scheme)) as passes composed from the shader
/// files ([`ShaderLibrary`]). The whole step runs on the device: hashing
/// with `atomicAdd` counts, a multi-level scan, scatter into bucket order,
/// periodic reordering of the particle arrays into that order, neighbour
/// lists (or the 3^D cells on the fly, [`NeighbourMode`]), density, forces,
/// the CFL step and integration. Steps are submitted in batches of up to 64
/// with one readback of a few hundred status bytes per batch; `snapshot`
/// reads the state, in original particle order.
///
/// Neighbour lists have one capacity for all particles, taken from the last
/// maximum with a margin. A step whose lists overflow stops the batch before
/// it integrates, the lists grow, and the step is taken again: lists are
/// never truncated. Where lists of the needed size exceed the device's
/// buffer limits, the solver falls back to on-the-fly neighbours.
pub struct GpuSolver<const D: usize> {
    pub(crate) ctx: Arc<GpuContext>,
    pub(crate) model: Model<f32, D>,
    library: ShaderLibrary,
    scheme: GpuScheme,
    params: Params,
    pub(crate) n: u32,
    mode: NeighbourMode,
    cap: u32,
    regrows: u64,
    pub(crate) bufs: Buffers,
    passes: Vec<Prepared>,
    scan: Scan,
    pub(crate) parity: usize,
    pub(crate) time: f64,
    pub(crate) stats: StepStats,
    pub(crate) speed_bits: u32,
    /// Iterations recorded per submission of each iterated group: they
    /// start at [`FIRST_CHUNK`], double each time a group runs out of
    /// them, and follow the most a step of the latest batch took (the
    /// power of two at or above it), within the group's most.
    chunks: [u32; 4],
    /// The probes' pipeline and buffers; `None` without probes.
    pub(crate) probes: Option<GpuProbes>,
}

/// Iterations of an iterated group first recorded per submission.
const FIRST_CHUNK: u32 = 8;

impl<const D: usize> std::fmt::Debug for GpuSolver<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "GpuSolver<{D}>({} particles on {}, {:?} neighbours, {})",
            self.n,
            self.ctx.describe(),
            self.mode,
            self.scheme.name
        )
    }
}

/// The most primitive shapes the container's SDF may hold on the GPU. The
/// SDF is generated into the shader of every pass that evaluates it, and
/// the driver's compile time grows faster than the tree: on lavapipe 16
/// shapes build the solver in 1.0 s, 32 in 2.8 s, 64 in 11 s, 128 in 58 s
/// (`sdf_compile_cost`, BENCHMARKS.md). Larger trees are refused at once
/// with this figure, not compiled for minutes.
pub const MAX_SDF_SHAPES: usize = 32;

/// The list capacity for a largest neighbour count of `max`.
fn capacity_for(max: u32) -> u32 {
    max + max / 4 + 4
}

fn shader_error(e: crate::shaders::ShaderError) -> SolverError {
    SolverError::Device(e.to_string())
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
        Self::from_setup(Setup::new(scene)?, ctx, mode)
    }

    /// Builds the solver for a resolved model and its initial particles on
    /// `ctx`, finding neighbours by `mode`.
    pub fn from_setup(
        setup: Setup<f32, D>,
        ctx: Arc<GpuContext>,
        mode: NeighbourMode,
    ) -> Result<Self, SolverError> {
        sph_core::constants::assert_dimension::<D>();
        let Setup { model, particles } = setup;
        // The scheme's passes first: what the device does not run (a Krylov
        // solver) is refused before anything is allocated.
        let scheme = scheme::for_model(&model, mode)?;
        let shapes = model.walls.geometry.shapes();
        if shapes > MAX_SDF_SHAPES {
            return Err(SolverError::Capacity {
                what: "primitive shapes in the container's SDF on the gpu backend".into(),
                needed: shapes as u64,
                limit: MAX_SDF_SHAPES as u64,
                hint: "the GPU compiles the SDF into its shaders, and the driver's compile time \
                       grows faster than the tree (lavapipe: 32 shapes 2.8 s, 128 shapes 58 s); \
                       merge shapes (one box for a row of boxes, a half-space for a floor) or use \
                       --backend rayon, which evaluates any tree"
                    .into(),
            });
        }
        let outside = {
            let sdf = model.walls.geometry.build::<f32, D>()?;
            particles
                .positions
                .iter()
                .filter(|x| sdf.distance(x) < 0.0)
                .count() as u64
        };
        let mut library = ShaderLibrary::new::<D>(&model.walls.geometry).map_err(shader_error)?;
        let device = &ctx.device;
        // Errors in creating buffers and pipelines come back as errors, not
        // as wgpu's default panic.
        let oom_scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation_scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        // The first step's CFL limit and shift read the initial largest
        // speed, as the CPU's do.
        let initial_speed = particles
            .velocities
            .iter()
            .map(|v| v.norm())
            .fold(0.0f32, f32::max);
        let bufs = Buffers::new::<D>(&ctx, &model, &particles)?;
        let n = bufs.n;
        let scan = Scan::new(&ctx, &mut library, &bufs.counts, bufs.buckets + 1)?;
        let params = Params::new(&model, n, bufs.buckets - 1, u32::MAX, bufs.table_intervals)?;
        let mut solver = Self {
            ctx: ctx.clone(),
            model,
            library,
            scheme,
            params,
            n,
            mode,
            cap: 0,
            regrows: 0,
            bufs,
            passes: Vec::new(),
            scan,
            parity: 0,
            time: 0.0,
            stats: StepStats {
                particles_outside: outside,
                ..StepStats::default()
            },
            speed_bits: initial_speed.to_bits(),
            chunks: [FIRST_CHUNK; 4],
            probes: None,
        };
        let prepared = solver.prepare_passes();
        let probes = GpuProbes::new(&solver.ctx, &mut solver.library, &solver.model, mode);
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
        prepared?;
        solver.probes = probes?;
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

    /// The model this solver was built with.
    pub fn model(&self) -> &Model<f32, D> {
        &self.model
    }

    /// The passes of one step, in order.
    #[must_use]
    pub fn scheme_outline(&self) -> Vec<String> {
        self.scheme.outline()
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

    /// Composes and compiles (or takes from the context's cache) the
    /// pipelines of the current scheme and mode.
    fn prepare_passes(&mut self) -> Result<(), SolverError> {
        let defs = ShaderDefs::for_model(&self.model, self.mode);
        let mut prepared = Vec::new();
        for pass in self.scheme.passes() {
            let d = defs.for_pass(pass);
            let module = self.library.compose(pass, &d).map_err(shader_error)?;
            let compiled = self.ctx.pipeline(pass.name(), &module, "main")?;
            prepared.push(Prepared {
                pass,
                compiled,
                bind: None,
            });
        }
        self.passes = prepared;
        Ok(())
    }

    /// (Re)creates every bind group from the current buffers.
    fn bind(&mut self) {
        let device = &self.ctx.device;
        for p in &mut self.passes {
            let bindings = &p.compiled.bindings;
            let bufs = &self.bufs;
            let layout = &p.compiled.layout;
            let name = p.pass.name();
            p.bind = Some([0, 1].map(|c| {
                let entries: Vec<wgpu::BindGroupEntry<'_>> = bindings
                    .iter()
                    .filter_map(|b| {
                        bufs.at(b.binding, c).map(|buf| wgpu::BindGroupEntry {
                            binding: b.binding,
                            resource: buf.as_entire_binding(),
                        })
                    })
                    .collect();
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(name),
                    layout,
                    entries: &entries,
                })
            }));
        }
    }

    fn write_params(&mut self) {
        self.params.cap = if self.mode == NeighbourMode::Lists {
            self.cap
        } else {
            u32::MAX
        };
        self.ctx
            .queue
            .write_buffer(&self.bufs.params, 0, bytemuck::bytes_of(&self.params));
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
            self.scheme = scheme::for_model(&self.model, self.mode)?;
            self.prepare_passes()?;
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
        cpass.set_pipeline(&p.compiled.pipeline);
        cpass.set_bind_group(0, &bind[c], &[]);
        if pass.single() {
            cpass.dispatch_workgroups(1, 1, 1);
        } else {
            let (x, y) = dispatch_size(self.n.div_ceil(WORKGROUP_SIZE));
            cpass.dispatch_workgroups(x, y, 1);
        }
    }

    /// Records the grid of the state at parity `c` (hash, scan, scatter),
    /// for a probe sample between steps.
    pub(crate) fn record_grid(&self, cpass: &mut wgpu::ComputePass<'_>, c: usize) {
        self.record(cpass, Pass::Hash, c);
        self.scan.record(cpass);
        self.record(cpass, Pass::Scatter, c);
    }

    /// Records `nodes` from parity `c`; `reorder` records the reorder
    /// passes, `first` the first step's.
    fn record_nodes(
        &self,
        cpass: &mut wgpu::ComputePass<'_>,
        nodes: &[PassNode],
        c: usize,
        (reorder, first): (bool, bool),
    ) {
        for node in nodes {
            match node {
                PassNode::Pass(p) => self.record(cpass, *p, c),
                PassNode::Scan => self.scan.record(cpass),
                PassNode::OnReorder(ps) => {
                    if reorder {
                        for &p in ps {
                            self.record(cpass, p, c);
                        }
                    }
                }
                PassNode::FirstStep(ps) => {
                    if first {
                        for &p in ps {
                            self.record(cpass, p, c);
                        }
                    }
                }
                PassNode::Iterate { group, body, max } => {
                    self.record(cpass, Pass::IterationBegin, c);
                    self.record_iterations(cpass, *group, body, *max, c);
                }
            }
        }
    }

    /// Iterations recorded per submission of group `group` with most
    /// iterations `max`.
    fn recorded(&self, group: u32, max: u32) -> u32 {
        self.chunks
            .get(group as usize)
            .copied()
            .unwrap_or(max)
            .clamp(1, max.max(1))
    }

    /// Records the iterations of group `group` one submission takes, and
    /// the group's end.
    fn record_iterations(
        &self,
        cpass: &mut wgpu::ComputePass<'_>,
        group: u32,
        body: &[Pass],
        max: u32,
        c: usize,
    ) {
        for _ in 0..self.recorded(group, max) {
            for &p in body {
                self.record(cpass, p, c);
            }
            self.record(cpass, Pass::IterationCheck(group), c);
        }
        self.record(cpass, Pass::IterationEnd, c);
    }

    /// Records as many iterations per group as the most a step of `batch`
    /// took (rounded up to a power of two), so that converged iterations
    /// cost few empty dispatches and most steps need no continuation.
    fn follow_iterations(&mut self, batch: &Batch) {
        for (g, c) in self.chunks.iter_mut().enumerate() {
            let most = batch.words[st::GROUP_MOST + g];
            if most > 0 {
                *c = most.next_power_of_two().max(*c / 2);
            }
        }
    }

    /// Goes on with the step under way from iterated group `group`, which
    /// ran out of recorded iterations: the batch words of the halted batch
    /// cleared (the host has booked them), its per-step words kept.
    fn submit_continuation(&self, group: u32) -> Result<Batch, SolverError> {
        let q = &self.ctx.queue;
        let zero = |k: usize, words: usize| {
            q.write_buffer(
                &self.bufs.status,
                (k * 4) as u64,
                bytemuck::cast_slice(&vec![0u32; words]),
            );
        };
        zero(st::HALT, 1);
        zero(st::STEPS, 1);
        zero(st::GUARD, 1);
        zero(st::BATCH_ITERATIONS, 2);
        zero(st::BATCH_UNCONVERGED, 1);
        zero(st::GROUP_MOST, 4);
        let at = self
            .scheme
            .step
            .iter()
            .position(|n| matches!(n, PassNode::Iterate { group: g, .. } if *g == group))
            .ok_or_else(|| SolverError::Device(format!("no iterated group {group} to continue")))?;
        let mut enc = self.encoder();
        {
            let mut cpass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("step, continued"),
                timestamp_writes: None,
            });
            if let PassNode::Iterate { body, max, .. } = &self.scheme.step[at] {
                self.record_iterations(&mut cpass, group, body, *max, self.parity);
            }
            self.record_nodes(
                &mut cpass,
                &self.scheme.step[at + 1..],
                self.parity,
                (false, false),
            );
        }
        self.finish(enc)
    }

    /// Records one step (or, with `initial`, the initial state's grid and
    /// densities) from parity `c`; `reorder` and `first` as
    /// [`record_nodes`](Self::record_nodes) takes them.
    fn record_step(
        &self,
        enc: &mut wgpu::CommandEncoder,
        c: usize,
        initial: bool,
        flags: (bool, bool),
    ) {
        enc.clear_buffer(&self.bufs.counts, 0, None);
        enc.clear_buffer(&self.bufs.cursor, 0, None);
        let mut cpass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(if initial { "initial state" } else { "step" }),
            timestamp_writes: None,
        });
        let nodes = if initial {
            &self.scheme.initial
        } else {
            &self.scheme.step
        };
        self.record_nodes(&mut cpass, nodes, c, flags);
    }

    /// Clears the status words for a submission that takes no step (the
    /// passes skip a halted state).
    pub(crate) fn clear_status(&self) {
        self.ctx.queue.write_buffer(
            &self.bufs.status,
            0,
            bytemuck::cast_slice(&st::initial(f32::INFINITY, 0, 0.0)),
        );
    }

    /// Runs the grid and density of the current state (no step).
    fn submit_initial(&self) -> Result<Batch, SolverError> {
        self.clear_status();
        let mut enc = self.encoder();
        self.record_step(&mut enc, self.parity, true, (false, false));
        self.finish(enc)
    }

    /// The most steps one submission takes.
    fn batch_limit(&self) -> u64 {
        let per_step = self
            .scheme
            .dispatches_per_step(|g, max| self.recorded(g, max))
            .max(1);
        ((MAX_DISPATCHES / per_step).clamp(1, st::MAX_BATCH)) as u64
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
                self.model
                    .damping
                    .map_or(0.0, |d| (d.until - self.time) as f32),
            )),
        );
        let every = self.model.reorder_every.max(1);
        let mut enc = self.encoder();
        for s in 0..k {
            let global = self.stats.step + s + 1;
            let c = (self.parity + s as usize) % 2;
            self.record_step(
                &mut enc,
                c,
                false,
                (global.is_multiple_of(every), global == 1),
            );
        }
        self.finish(enc)
    }

    pub(crate) fn encoder(&self) -> wgpu::CommandEncoder {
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
                    if has_landed(self.time, t, self.stats.dt) {
                        break;
                    }
                    (t - self.time) as f32
                }
                None => f32::INFINITY,
            };
            let k = steps.min(self.batch_limit());
            let mut batch = self.submit_steps(k, remaining)?;
            self.commit(&batch);
            while batch.halt == st::HALT_CONTINUE {
                let group = batch.words[st::ITER_GROUP];
                if let Some(c) = self.chunks.get_mut(group as usize) {
                    *c = c.saturating_mul(2);
                }
                steps = steps.saturating_sub(batch.steps);
                batch = self.submit_continuation(group)?;
                self.commit(&batch);
            }
            steps -= batch.steps.min(steps);
            self.follow_iterations(&batch);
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
        // The batch's solve totals, the in-progress step's finished groups
        // included (a continuation clears them once booked).
        if let SchemeKind::Dfsph(_) = self.model.scheme {
            self.stats.unconverged_solves += u64::from(w[st::BATCH_UNCONVERGED]);
            self.stats.solve_iterations += u64_at(w, st::BATCH_ITERATIONS);
        }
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
        let last = |k: usize, prev: u64| {
            if halted_in_step {
                prev
            } else {
                u64::from(w[k])
            }
        };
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
            particles_outside: last(st::OUTSIDE, self.stats.particles_outside),
            iterations: last(st::ITERATIONS, u64::from(self.stats.iterations)) as u32,
            divergence_solve: SolveStats::default(),
            density_solve: SolveStats::default(),
            unconverged_solves: self.stats.unconverged_solves,
            solve_iterations: self.stats.solve_iterations,
        };
        if let SchemeKind::Dfsph(_) = self.model.scheme {
            let solve = |k: usize| {
                let error = f32_at(w, st::DF_ERROR + k);
                SolveStats {
                    iterations: w[st::DF_ITERS + k],
                    error: f64::from(error),
                    converged: error <= self.params.iter_tolerance[k],
                }
            };
            if !halted_in_step {
                self.stats.divergence_solve = solve(0);
                self.stats.density_solve = solve(1);
            }
        }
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
                0 => "pressure solve (non-finite residual)",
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

    /// The fields the scheme carries from step to step (the relaxation's
    /// weights; DFSPH's density and divergence stiffnesses and its power
    /// iteration's vector), field-major, each in id order; empty for
    /// schemes without one.
    pub fn carried(&self) -> Result<Vec<f64>, SolverError> {
        let fields = self.model.scheme.carried_fields();
        if fields == 0 {
            return Ok(Vec::new());
        }
        let n = self.n as usize;
        let ids = readback::read::<u32>(&self.ctx, &self.bufs.ids, n as u64 * 4)?;
        let values: Vec<f64> =
            readback::read::<f32>(&self.ctx, &self.bufs.carried, (fields * n) as u64 * 4)?
                .into_iter()
                .map(f64::from)
                .collect();
        Ok(values
            .chunks(n.max(1))
            .flat_map(|field| by_id(&ids, field))
            .collect())
    }

    pub(crate) fn read_vec(&self, buf: &wgpu::Buffer) -> Result<Vec<SVector<f64, D>>, SolverError> {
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

    /// The statistics the latest batch's status words gave: no readback of
    /// particle state.
    fn stats(&self) -> StepStats {
        self.stats
    }

    fn backend(&self) -> &'static str {
        "gpu"
    }

    fn probe(&mut self) -> Result<Vec<ProbeReading>, SolverError> {
        let sums = self.probe_sums()?;
        Ok(self.model.probes.readings(&sums))
    }

    fn save_state(&self) -> Result<SolverState<D>, SolverError> {
        self.save()
    }

    fn restore_state(&mut self, state: &SolverState<D>) -> Result<(), SolverError> {
        self.restore(state)
    }
}
