//! Scene validation: every problem at once, each with its field path.

use super::{
    BoundaryModel, DensitySpec, InitialFlow, MAX_MOVING_WALLS, PressureForm, PressureSolver,
    Problems, Scene, ShiftingSpec, TimeStep, ViscositySpec, WallFriction, short,
};
use super::{MAX_PROBES, ProbeSpec, valid_probe_name};
use crate::eos::EosSpec;
use crate::geometry::{Sdf, SdfSpec};
use crate::probes::{GAUGE_SPACING, MAX_GAUGE_POINTS};

/// The most particles a scene may hold: ids are `u32` on the GPU.
pub const MAX_PARTICLES: u64 = u32::MAX as u64;

/// The most neighbours a particle's support may hold on the finest fluid
/// lattice (the support's area or volume over the spacing's): a support of
/// 56 spacings in 2D, 13 in 3D. SPH steps take 2 to 6 spacings; beyond
/// this bound a step costs millions of pair terms a particle, and the
/// lattice sums of the kernel-sum volume and the shift's stability bound
/// (`sph_core::kernels::lattice_sum`, `concentration_stiffness`) would run
/// for hours when the scene is resolved.
pub const MAX_NEIGHBOURS: f64 = 10_000.0;

/// A computed coordinate for a message: six significant digits, short.
fn rounded(v: f64) -> String {
    short(format!("{v:.5e}").parse().unwrap_or(v))
}

impl Scene {
    /// Checks every field and every cross-field rule; `Err` lists all
    /// problems found, in field order.
    ///
    /// # Example
    /// ```
    /// # let text = include_str!("../../tests/data/minimal_2d.toml");
    /// use sph_core::scene::Scene;
    /// let mut scene: Scene = toml::from_str(text).unwrap();
    /// scene.fluid[0].spacing = -0.1;
    /// let problems = scene.validate().unwrap_err();
    /// assert!(problems.to_string().contains("fluid[0].spacing: must be finite and > 0, got -0.1"));
    /// ```
    pub fn validate(&self) -> Result<(), Problems> {
        let mut p = Problems::default();
        let dim = if matches!(self.dimension, 2 | 3) {
            self.dimension
        } else {
            p.push(
                "dimension",
                format!("must be 2 or 3, got {}", self.dimension),
            );
            0
        };
        if self.name.trim().is_empty() {
            p.push("name", "must not be empty");
        }
        self.validate_fluid(dim, &mut p);
        self.validate_physics(dim, &mut p);
        self.validate_boundary(dim, &mut p);
        self.validate_time(&mut p);
        self.validate_domain(dim, &mut p);
        self.validate_probes(dim, &mut p);
        if self.output.every == 0 {
            p.push("output.every", "must be >= 1 (steps between frames), got 0");
        }
        if self.numerics.reorder_every == 0 {
            p.push(
                "numerics.reorder_every",
                "must be >= 1 (steps between reorders), got 0",
            );
        }
        if let Some(v) = self.numerics.speed_limit {
            p.positive("numerics.speed_limit", v);
        }
        if p.is_empty() && dim != 0 {
            self.validate_fluid_inside(&mut p);
        }
        if p.is_empty() { Ok(()) } else { Err(p) }
    }

    fn validate_fluid(&self, dim: usize, p: &mut Problems) {
        let before = p.0.len();
        if self.fluid.is_empty() {
            p.push("fluid", "must hold at least one block ([[fluid]])");
        }
        let mut total: u64 = 0;
        for (b, block) in self.fluid.iter().enumerate() {
            let path = format!("fluid[{b}]");
            p.vector(&format!("{path}.origin"), &block.origin, dim);
            if dim != 0 && block.counts.len() != dim {
                p.push(
                    format!("{path}.counts"),
                    format!(
                        "must have {dim} entries for a {dim}D scene, got {}",
                        block.counts.len()
                    ),
                );
            }
            for (k, c) in block.counts.iter().enumerate() {
                if *c == 0 {
                    p.push(format!("{path}.counts[{k}]"), "must be >= 1, got 0");
                }
            }
            let n = block
                .counts
                .iter()
                .try_fold(1u64, |acc, c| acc.checked_mul(*c));
            total = total.saturating_add(n.unwrap_or(u64::MAX));
            p.positive(&format!("{path}.spacing"), block.spacing);
            if block.mass.is_some() && block.density.is_some() {
                p.push(
                    format!("{path}.mass"),
                    "give at most one of `mass` and `density`",
                );
            }
            if block.mass.is_some() && !block.volume.is_cell() {
                p.push(
                    format!("{path}.volume"),
                    "applies only without `mass` (the mass is then density * volume): remove one",
                );
            }
            if let Some(m) = block.mass {
                p.positive(&format!("{path}.mass"), m);
            }
            if let Some(d) = block.density {
                p.positive(&format!("{path}.density"), d);
            }
            if let Some(v) = &block.velocity {
                p.vector(&format!("{path}.velocity"), v, dim);
            }
            if let Some(flow) = &block.flow {
                self.validate_flow(&path, block, flow, dim, p);
            }
        }
        if dim != 0 && p.0.len() == before {
            self.validate_distinct(dim, p);
        }
        if total > MAX_PARTICLES {
            p.push(
                "fluid",
                format!("holds {total} particles, more than the {MAX_PARTICLES} allowed"),
            );
        }
    }

    /// Particles must start apart: a spacing the coordinates can resolve
    /// in f32 (the GPU's and the f32 solvers' precision), and no two blocks
    /// whose lattices share a region (identical blocks would stack every
    /// particle on another).
    fn validate_distinct(&self, dim: usize, p: &mut Problems) {
        // Each block's cells: [origin - s/2, origin + (n - 1/2) s] per axis.
        let boxes: Vec<(Vec<f64>, Vec<f64>)> = self
            .fluid
            .iter()
            .map(|b| {
                let lo = (0..dim).map(|k| b.origin[k] - 0.5 * b.spacing).collect();
                let hi = (0..dim)
                    .map(|k| b.origin[k] + (b.counts[k] as f64 - 0.5) * b.spacing)
                    .collect();
                (lo, hi)
            })
            .collect();
        for (b, block) in self.fluid.iter().enumerate() {
            let (lo, hi) = &boxes[b];
            let reach = lo.iter().chain(hi).fold(0.0f64, |m, x| m.max(x.abs()));
            // Apart in f32 at the block's largest coordinate, and a normal f32.
            let finest = (64.0 * f64::from(f32::EPSILON) * reach).max(f64::from(f32::MIN_POSITIVE));
            if block.spacing < finest {
                p.push(
                    format!("fluid[{b}].spacing"),
                    format!(
                        "{} is too fine for coordinates as large as {}: neighbouring particles \
                         would coincide in f32; use a spacing >= {} or move the block nearer the origin",
                        short(block.spacing),
                        rounded(reach),
                        rounded(finest)
                    ),
                );
            }
        }
        for b in 1..self.fluid.len() {
            for a in 0..b {
                let (la, ha) = &boxes[a];
                let (lb, hb) = &boxes[b];
                let slack = 1e-6 * self.fluid[a].spacing.min(self.fluid[b].spacing);
                let overlap = (0..dim).all(|k| la[k] < hb[k] - slack && lb[k] < ha[k] - slack);
                if overlap {
                    let region: Vec<String> = (0..dim)
                        .map(|k| {
                            format!(
                                "[{}, {}]",
                                rounded(la[k].max(lb[k])),
                                rounded(ha[k].min(hb[k]))
                            )
                        })
                        .collect();
                    p.push(
                        format!("fluid[{b}]"),
                        format!(
                            "overlaps fluid[{a}] in {}: particles of the two blocks would start on \
                             top of each other; move `origin` or shrink `counts` so that the blocks \
                             only touch",
                            region.join(" x ")
                        ),
                    );
                }
            }
        }
    }

    /// A block's initial flow: alone (it sets the velocity and the
    /// density), in its dimension, with positive parameters.
    fn validate_flow(
        &self,
        path: &str,
        block: &super::FluidBlock,
        flow: &InitialFlow,
        dim: usize,
        p: &mut Problems,
    ) {
        for (given, field) in [
            (block.velocity.is_some(), "velocity"),
            (block.mass.is_some(), "mass"),
            (block.density.is_some(), "density"),
        ] {
            if given {
                p.push(
                    format!("{path}.{field}"),
                    format!(
                        "cannot be given with `flow`, which sets each particle's velocity and \
                         density: remove `{field}` or `flow`"
                    ),
                );
            }
        }
        match *flow {
            InitialFlow::TaylorGreen { speed, period } => {
                if dim == 3 {
                    p.push(
                        format!("{path}.flow"),
                        "`taylor-green` is a 2D flow; use it in a 2D scene",
                    );
                }
                p.positive(&format!("{path}.flow.speed"), speed);
                p.positive(&format!("{path}.flow.period"), period);
            }
        }
    }

    fn validate_physics(&self, dim: usize, p: &mut Problems) {
        let ph = &self.physics;
        p.positive("physics.smoothing_length", ph.smoothing_length);
        if let (Some(neighbours), Some(dx)) = (self.lattice_neighbours(), self.min_spacing()) {
            let spans = ph.smoothing_length / dx;
            if neighbours > MAX_NEIGHBOURS || !neighbours.is_finite() {
                p.push(
                    "physics.smoothing_length",
                    format!(
                        "the support spans {} times the finest fluid spacing ({}): about \
                         {neighbours:.0} neighbours a particle, more than {MAX_NEIGHBOURS} \
                         that a step can afford (SPH takes 2 to 6 spacings); shorten \
                         smoothing_length or coarsen the fluid's spacing",
                        rounded(spans),
                        short(dx)
                    ),
                );
            }
        }
        p.positive("physics.rest_density", ph.rest_density);
        p.vector("physics.gravity", &ph.gravity, dim);
        if !ph.kernels.density.has_finite_centre() {
            p.push(
                "physics.kernels.density",
                format!("`{}` is singular at r = 0 and cannot sum density; use spiky, poly6, cubic-spline or wendland-c2", ph.kernels.density),
            );
        }
        if !ph.kernels.pressure.has_finite_centre() {
            p.push(
                "physics.kernels.pressure",
                format!("`{}` has an unbounded gradient at r = 0; use spiky, poly6, cubic-spline or wendland-c2", ph.kernels.pressure),
            );
        }
        if matches!(ph.viscosity, ViscositySpec::Mueller { .. })
            && !ph.kernels.viscosity.has_laplacian()
        {
            p.push(
                "physics.kernels.viscosity",
                format!("`{}` has no Laplacian at r = 0; use viscosity, poly6, cubic-spline or wendland-c2", ph.kernels.viscosity),
            );
        }
        self.validate_pressure_solver(p);
        if let Some(ShiftingSpec::Lind { coefficient }) = ph.shifting {
            p.positive("physics.shifting.coefficient", coefficient);
        }
        match ph.eos {
            None => {}
            Some(EosSpec::Linear { stiffness, .. }) => {
                p.positive("physics.eos.stiffness", stiffness)
            }
            Some(EosSpec::Tait {
                sound_speed, gamma, ..
            }) => {
                p.positive("physics.eos.sound_speed", sound_speed);
                if !(gamma.is_finite() && (1.0..=20.0).contains(&gamma)) {
                    p.push(
                        "physics.eos.gamma",
                        format!("must be in [1, 20], got {}", short(gamma)),
                    );
                }
            }
        }
        match ph.viscosity {
            ViscositySpec::None => {}
            ViscositySpec::Mueller { mu } => p.non_negative("physics.viscosity.mu", mu),
            ViscositySpec::Morris { nu } => p.non_negative("physics.viscosity.nu", nu),
            ViscositySpec::Monaghan { alpha, beta } => {
                p.non_negative("physics.viscosity.alpha", alpha);
                p.non_negative("physics.viscosity.beta", beta);
            }
        }
        if let Some(d) = ph.damping {
            p.positive("physics.damping.rate", d.rate);
            p.positive("physics.damping.until", d.until);
        }
        if let DensitySpec::Continuity { delta, .. } = ph.density
            && !(delta.is_finite() && (0.0..=1.0).contains(&delta))
        {
            p.push(
                "physics.density.delta",
                format!("must be in [0, 1] (0.1 is usual), got {}", short(delta)),
            );
        }
    }

    /// `[physics.pressure]` and the fields each pressure solver needs or
    /// refuses: the state equation needs `physics.eos`; DFSPH has no
    /// equation of state, sums or transports density (the continuity
    /// equation without diffusion), takes the symmetric pressure form and
    /// no artificial viscosity (which needs a speed of sound).
    fn validate_pressure_solver(&self, p: &mut Problems) {
        let ph = &self.physics;
        match ph.pressure {
            PressureSolver::StateEquation => {
                if ph.eos.is_none() {
                    p.push(
                        "physics.eos",
                        "missing: the state-equation pressure needs an equation of state, e.g. eos = { type = \"tait\", sound_speed = 20.0, gamma = 7.0 } (or choose [physics.pressure] type = \"dfsph\")",
                    );
                }
            }
            PressureSolver::Dfsph {
                max_density_error,
                max_divergence_error,
                max_iterations,
                ..
            } => {
                let solver = "physics.pressure";
                for (name, v) in [
                    ("max_density_error", max_density_error),
                    ("max_divergence_error", max_divergence_error),
                ] {
                    if !(v.is_finite() && v > 0.0 && v <= 0.1) {
                        p.push(
                            format!("{solver}.{name}"),
                            format!("must be in (0, 0.1] (a mean relative density error; 1e-3 is usual), got {}", short(v)),
                        );
                    }
                }
                if max_iterations == 0 {
                    p.push(format!("{solver}.max_iterations"), "must be >= 1, got 0");
                }
                let unused = "is not used by [physics.pressure] type = \"dfsph\"";
                if ph.eos.is_some() {
                    p.push(
                        "physics.eos",
                        format!("{unused}, which solves for pressure instead of taking it from an equation of state: remove it"),
                    );
                }
                if ph.pressure_form == Some(PressureForm::Seed) {
                    p.push(
                        "physics.pressure_form",
                        format!("`seed` {unused}, whose pressure force is the symmetric form: remove it or write \"symmetric\""),
                    );
                }
                if ph.kernels.pressure != ph.kernels.density {
                    p.push(
                        "physics.kernels.pressure",
                        format!(
                            "DFSPH's pressure force takes the density kernel's gradient (its pressure system is the summed density's time derivative): set pressure = \"{}\" like density, not `{}`",
                            ph.kernels.density, ph.kernels.pressure
                        ),
                    );
                }
                if let DensitySpec::Continuity { delta, .. } = ph.density
                    && delta != 0.0
                {
                    p.push(
                        "physics.density.delta",
                        format!(
                            "DFSPH transports density by its pressure system's own divergence, without diffusion (whose rate needs a speed of sound, which DFSPH has none of): set delta = 0, not {}",
                            short(delta)
                        ),
                    );
                }
                if matches!(ph.viscosity, ViscositySpec::Monaghan { .. }) {
                    p.push(
                        "physics.viscosity",
                        format!("`monaghan` {unused}: its artificial viscosity needs a speed of sound, which DFSPH has none of; use {{ type = \"morris\", nu = ... }}, {{ type = \"mueller\", mu = ... }} or \"none\""),
                    );
                }
            }
        }
    }

    fn validate_boundary(&self, dim: usize, p: &mut Problems) {
        let b = &self.boundary;
        b.geometry.validate("boundary.geometry", dim, p);
        match b.model {
            BoundaryModel::None => {}
            BoundaryModel::Penalty {
                stiffness,
                particle_radius,
            } => {
                p.positive("boundary.model.stiffness", stiffness);
                p.positive("boundary.model.particle_radius", particle_radius);
            }
            BoundaryModel::DensityMap { resolution, .. } => {
                if !(16..=1 << 20).contains(&resolution) {
                    p.push(
                        "boundary.model.resolution",
                        format!("must be in [16, 1048576], got {resolution}"),
                    );
                }
            }
        }
        if let Some(g) = b.guard {
            p.non_negative("boundary.guard.margin", g.margin);
        }
        if let Some(WallFriction::Spalding {
            kinematic_viscosity,
        }) = b.friction
        {
            p.positive("boundary.friction.kinematic_viscosity", kinematic_viscosity);
            if !matches!(b.model, BoundaryModel::DensityMap { .. }) {
                p.push(
                    "boundary.friction",
                    "wall friction spreads the wall's stress by the density map's kernel share: \
                     set boundary.model = { type = \"density-map\" }, or remove boundary.friction",
                );
            }
        }
        self.validate_moving_walls(dim, p);
    }

    /// `boundary.moving`: at most [`MAX_MOVING_WALLS`] faces of an
    /// `inside-box` container, named by their normals, moving along
    /// themselves, through Morris et al.'s no-slip walls.
    fn validate_moving_walls(&self, dim: usize, p: &mut Problems) {
        let b = &self.boundary;
        if b.moving.is_empty() || dim == 0 {
            return;
        }
        if b.moving.len() > MAX_MOVING_WALLS {
            p.push(
                "boundary.moving",
                format!(
                    "at most {MAX_MOVING_WALLS} walls may move, got {}",
                    b.moving.len()
                ),
            );
        }
        let morris = matches!(self.physics.viscosity, ViscositySpec::Morris { nu } if nu > 0.0);
        if !(morris && matches!(b.model, BoundaryModel::DensityMap { .. })) {
            p.push(
                "boundary.moving",
                "moving walls drag the fluid through the no-slip walls of Morris et al.'s \
                 viscosity: set physics.viscosity = { type = \"morris\", nu = ... } and \
                 boundary.model = { type = \"density-map\" }",
            );
        }
        if !matches!(b.geometry, SdfSpec::InsideBox { .. }) {
            p.push(
                "boundary.moving",
                "only the faces of an `inside-box` container can move: set boundary.geometry \
                 to one, or remove boundary.moving",
            );
        }
        for (k, w) in b.moving.iter().enumerate() {
            let at = format!("boundary.moving[{k}]");
            if w.normal.len() != dim || w.velocity.len() != dim {
                p.push(&at, format!("normal and velocity need {dim} entries each"));
                continue;
            }
            if !w.normal.iter().chain(&w.velocity).all(|v| v.is_finite()) {
                p.push(&at, "normal and velocity must be finite");
                continue;
            }
            let len = w.normal.iter().map(|v| v * v).sum::<f64>().sqrt();
            // A face of the box: one axis, either sign.
            let axes = w.normal.iter().filter(|v| **v != 0.0).count();
            if len == 0.0 || axes != 1 {
                p.push(
                    format!("{at}.normal"),
                    format!(
                        "must be the normal of a face of the box (one nonzero entry, e.g. [0, -1] \
                         for the top wall), got {:?}",
                        w.normal
                    ),
                );
                continue;
            }
            let along: f64 = w.normal.iter().zip(&w.velocity).map(|(n, v)| n * v).sum();
            if along != 0.0 {
                p.push(
                    format!("{at}.velocity"),
                    format!(
                        "a wall moves along itself only (the geometry does not move): the \
                         component along the normal must be 0, got {}",
                        short(along / len)
                    ),
                );
            }
        }
    }

    /// `[[probe]]` and `output.probe_interval`: names that are distinct CSV
    /// columns, positions of the scene's dimension (inside the box on a
    /// periodic axis), gauges with a length and gravity to point against.
    fn validate_probes(&self, dim: usize, p: &mut Problems) {
        if self.probes.len() > MAX_PROBES {
            p.push(
                "probe",
                format!(
                    "at most {MAX_PROBES} probes, got {}: merge gauges or sample fewer points",
                    self.probes.len()
                ),
            );
        }
        if let Some(dt) = self.output.probe_interval {
            p.positive("output.probe_interval", dt);
            if self.probes.is_empty() {
                p.push(
                    "output.probe_interval",
                    "the scene has no [[probe]] to sample: add one, or remove probe_interval",
                );
            }
        }
        let h = self.physics.smoothing_length;
        let gravity = self.physics.gravity.iter().any(|&g| g != 0.0);
        for (k, probe) in self.probes.iter().enumerate() {
            let at = format!("probe[{k}]");
            let name = probe.name();
            if !valid_probe_name(name) {
                p.push(
                    format!("{at}.name"),
                    format!(
                        "must be 1 to 64 letters, digits, '_', '-' or '.' (it names a column of \
                         probes.csv), got {name:?}"
                    ),
                );
            } else if let Some(j) = self.probes[..k].iter().position(|q| q.name() == name) {
                p.push(
                    format!("{at}.name"),
                    format!("{name:?} already names probe[{j}]: give each probe its own name"),
                );
            }
            let position = probe.position();
            p.vector(&format!("{at}.position"), position, dim);
            if let (Some(d), true) = (&self.domain, position.len() == dim) {
                let axes = d.periodic.iter().zip(d.lower.iter().zip(&d.upper));
                for (a, (&x, (&periodic, (&lo, &hi)))) in position.iter().zip(axes).enumerate() {
                    if periodic && x.is_finite() && !(lo <= x && x < hi) {
                        p.push(
                            format!("{at}.position[{a}]"),
                            format!(
                                "must lie inside the periodic domain [{}, {}) on axis {a}, got {}",
                                short(lo),
                                short(hi),
                                short(x)
                            ),
                        );
                    }
                }
            }
            if let ProbeSpec::Height { length, .. } = *probe {
                p.positive(&format!("{at}.length"), length);
                if !gravity {
                    p.push(
                        &at,
                        "a height gauge points up, against gravity, and physics.gravity is zero: \
                         use a pressure probe, or give the scene gravity",
                    );
                }
                if length.is_finite() && length > 0.0 && h.is_finite() && h > 0.0 {
                    let points = (length / (GAUGE_SPACING * h)).ceil() + 1.0;
                    if points > MAX_GAUGE_POINTS as f64 {
                        p.push(
                            format!("{at}.length"),
                            format!(
                                "a gauge samples a point every {GAUGE_SPACING} supports, at most \
                                 {MAX_GAUGE_POINTS} points: {} with support {} is {points}; \
                                 shorten it",
                                short(length),
                                short(h)
                            ),
                        );
                    }
                }
            }
        }
    }

    fn validate_time(&self, p: &mut Problems) {
        p.positive("time.duration", self.time.duration);
        match self.time.step {
            TimeStep::Fixed { dt } => p.positive("time.step.dt", dt),
            TimeStep::Cfl {
                lambda_v,
                lambda_f,
                lambda_nu,
                lambda_delta,
                dt_min,
                dt_max,
            } => {
                p.fraction("time.step.lambda_v", lambda_v);
                p.fraction("time.step.lambda_f", lambda_f);
                p.fraction("time.step.lambda_nu", lambda_nu);
                p.fraction("time.step.lambda_delta", lambda_delta);
                p.positive("time.step.dt_min", dt_min);
                p.positive("time.step.dt_max", dt_max);
                if dt_min.is_finite() && dt_max.is_finite() && dt_max < dt_min {
                    p.push(
                        "time.step.dt_max",
                        format!(
                            "must be >= dt_min ({}), got {}",
                            short(dt_min),
                            short(dt_max)
                        ),
                    );
                }
            }
        }
    }

    /// `[domain]`: one value per axis, finite and ordered corners, and
    /// each periodic axis at least `2 h` long (the minimum image counts a
    /// pair once only if no two of its images are within the support).
    fn validate_domain(&self, dim: usize, p: &mut Problems) {
        let Some(d) = &self.domain else { return };
        let mut sized = true;
        for (name, len) in [
            ("domain.lower", d.lower.len()),
            ("domain.upper", d.upper.len()),
            ("domain.periodic", d.periodic.len()),
        ] {
            if dim != 0 && len != dim {
                p.push(
                    name,
                    format!("must have {dim} entries (one per axis), got {len}"),
                );
                sized = false;
            }
        }
        if !sized || dim == 0 {
            return;
        }
        let h = self.physics.smoothing_length;
        for k in 0..dim {
            let (lo, hi) = (d.lower[k], d.upper[k]);
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                p.push(
                    format!("domain.upper[{k}]"),
                    format!(
                        "the corners must be finite with lower < upper, got lower {} and upper {}",
                        short(lo),
                        short(hi)
                    ),
                );
            } else if d.periodic[k] && hi - lo < 2.0 * h {
                p.push(
                    format!("domain.periodic[{k}]"),
                    format!(
                        "a periodic axis must be at least two supports long (2 h = {}), got {}: \
                         lengthen the box or shorten physics.smoothing_length",
                        short(2.0 * h),
                        short(hi - lo)
                    ),
                );
            }
        }
        if !self.domain_is_periodic() {
            return;
        }
        // Every particle starts inside the box on its periodic axes.
        for (b, block) in self.fluid.iter().enumerate() {
            let first = match dim {
                2 => outside_periodic::<2>(block, d),
                _ => outside_periodic::<3>(block, d),
            };
            if let Some((k, x)) = first {
                p.push(
                    format!("fluid[{b}]"),
                    format!(
                        "particle {k} at {x:?} starts outside the domain's periodic extent \
                         [{:?}, {:?}); move `origin`, or shrink `counts` or `spacing`",
                        d.lower, d.upper
                    ),
                );
            }
        }
    }

    /// Whether `[domain]` has a periodic axis.
    #[must_use]
    pub fn domain_is_periodic(&self) -> bool {
        self.domain
            .as_ref()
            .is_some_and(|d| d.periodic.iter().any(|&p| p))
    }

    /// Every particle must start strictly inside the fluid's domain.
    fn validate_fluid_inside(&self, p: &mut Problems) {
        match self.dimension {
            2 => self.fluid_inside::<2>(p),
            _ => self.fluid_inside::<3>(p),
        }
    }

    fn fluid_inside<const D: usize>(&self, p: &mut Problems) {
        let sdf = match self.boundary.geometry.build::<f64, D>() {
            Ok(s) => s,
            Err(e) => return p.push(format!("boundary.geometry.{}", e.name), e.message),
        };
        for (b, block) in self.fluid.iter().enumerate() {
            let mut outside = 0u64;
            let mut first = None;
            for (k, x) in block.lattice::<f64, D>().enumerate() {
                let phi = sdf.distance(&x);
                if phi <= 0.0 {
                    outside += 1;
                    first.get_or_insert((k, x, phi));
                }
            }
            if let Some((k, x, phi)) = first {
                p.push(
                    format!("fluid[{b}]"),
                    format!(
                        "{outside} particle(s) start outside the boundary geometry; the first is \
                         particle {k} at {:?} with distance {phi:.3e} (must be > 0 inside the fluid's \
                         domain); move `origin`, or shrink `counts` or `spacing`",
                        x.as_slice()
                    ),
                );
            }
        }
    }
}

/// The first particle of `block` outside `[lower, upper)` on a periodic
/// axis of `d`, with its index and position.
fn outside_periodic<const D: usize>(
    block: &super::FluidBlock,
    d: &super::DomainSpec,
) -> Option<(usize, Vec<f64>)> {
    block.lattice::<f64, D>().enumerate().find_map(|(k, x)| {
        let out = (0..D).any(|a| d.periodic[a] && !(d.lower[a] <= x[a] && x[a] < d.upper[a]));
        out.then(|| (k, x.as_slice().to_vec()))
    })
}
