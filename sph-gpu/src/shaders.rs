//! The shader library: the WGSL files under `sph-gpu/shaders/`, composed
//! with naga_oil into one naga module per pass, specialised by shader defs
//! read from the resolved model. Only the container (`sph::geometry`) is
//! generated ([`crate::geometry_wgsl`]); every scalar is a
//! uniform parameter ([`Params`](crate::layout::Params)), so a resized or
//! re-parameterised scene composes the same shaders.
//!
//! Composition and validation need no device: [`ShaderLibrary::compose`]
//! returns the validated naga module, which the tests check for every
//! built-in scene and every random scene without a Vulkan driver.

use crate::WORKGROUP_SIZE;
use crate::geometry_wgsl;
use crate::passes::{NeighbourMode, Pass};
use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderDefValue,
};
use sph_core::Real;
use sph_core::geometry::SdfSpec;
use sph_core::kernels::KernelKind;
use sph_core::model::{Model, SchemeKind, TimeStepping, Viscosity, WallKind};
use sph_core::scene::PressureForm;
use std::collections::{BTreeMap, HashMap};

/// The composable modules, in an order where each follows what it imports.
const MODULES: &[(&str, &str)] = &[
    (
        "common/params.wgsl",
        include_str!("../shaders/common/params.wgsl"),
    ),
    (
        "common/status.wgsl",
        include_str!("../shaders/common/status.wgsl"),
    ),
    (
        "common/reduce.wgsl",
        include_str!("../shaders/common/reduce.wgsl"),
    ),
    (
        "common/neighbour_stats.wgsl",
        include_str!("../shaders/common/neighbour_stats.wgsl"),
    ),
    (
        "common/particles.wgsl",
        include_str!("../shaders/common/particles.wgsl"),
    ),
    (
        "common/grid.wgsl",
        include_str!("../shaders/common/grid.wgsl"),
    ),
    (
        "common/domain.wgsl",
        include_str!("../shaders/common/domain.wgsl"),
    ),
    (
        "common/pairs.wgsl",
        include_str!("../shaders/common/pairs.wgsl"),
    ),
    (
        "common/cells.wgsl",
        include_str!("../shaders/common/cells.wgsl"),
    ),
    (
        "common/lists.wgsl",
        include_str!("../shaders/common/lists.wgsl"),
    ),
    (
        "common/lanes.wgsl",
        include_str!("../shaders/common/lanes.wgsl"),
    ),
    (
        "common/kernels.wgsl",
        include_str!("../shaders/common/kernels.wgsl"),
    ),
    (
        "common/kernel_roles.wgsl",
        include_str!("../shaders/common/kernel_roles.wgsl"),
    ),
    (
        "common/eos.wgsl",
        include_str!("../shaders/common/eos.wgsl"),
    ),
    (
        "common/density_map.wgsl",
        include_str!("../shaders/common/density_map.wgsl"),
    ),
    (
        "common/sdf.wgsl",
        include_str!("../shaders/common/sdf.wgsl"),
    ),
    (
        "common/walls.wgsl",
        include_str!("../shaders/common/walls.wgsl"),
    ),
];

/// Modules that import the generated geometry, added after it.
const AFTER_GEOMETRY: &[(&str, &str)] = &[
    (
        "wcsph/terms.wgsl",
        include_str!("../shaders/wcsph/terms.wgsl"),
    ),
    (
        "dfsph/common.wgsl",
        include_str!("../shaders/dfsph/common.wgsl"),
    ),
    (
        "dfsph/rate.wgsl",
        include_str!("../shaders/dfsph/rate.wgsl"),
    ),
    (
        "dfsph/source_end.wgsl",
        include_str!("../shaders/dfsph/source_end.wgsl"),
    ),
    (
        "dfsph/partials.wgsl",
        include_str!("../shaders/dfsph/partials.wgsl"),
    ),
];

/// A shader that could not be composed or did not validate: which pass,
/// and naga_oil's report with file, line and column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderError {
    /// The shader's file under `sph-gpu/shaders/` (or the generated
    /// geometry).
    pub file: String,
    /// The composer's report.
    pub report: String,
}

impl std::fmt::Display for ShaderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "shader {}: {}", self.file, self.report)
    }
}

impl std::error::Error for ShaderError {}

/// The shader defs of one solver: the dimension, the workgroup size and
/// every option of the model, by name (a def is present when the option is
/// on). Ordered, so that equal sets compare and print equal.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct ShaderDefs {
    defs: BTreeMap<String, u32>,
    flags: Vec<String>,
}

impl ShaderDefs {
    /// The defs of a model in dimension `D`, finding neighbours by `mode`.
    #[must_use]
    pub fn for_model<T: Real, const D: usize>(model: &Model<T, D>, mode: NeighbourMode) -> Self {
        let mut d = Self::base::<D>();
        if mode == NeighbourMode::Lists {
            d.flag("NEIGHBOUR_LISTS");
        }
        d.flag(&format!(
            "DENSITY_{}",
            kernel_def(model.density.kernel.kind())
        ));
        d.flag(&format!(
            "PRESSURE_{}",
            kernel_def(model.pressure.kernel.kind())
        ));
        if matches!(model.pressure.eos, Some(sph_core::eos::Eos::Tait(_))) {
            d.flag("EOS_TAIT");
        }
        let clamp = match model.pressure.eos {
            Some(sph_core::eos::Eos::Linear(l)) => l.clamp_negative,
            Some(sph_core::eos::Eos::Tait(t)) => t.clamp_negative,
            None => false,
        };
        if clamp {
            d.flag("CLAMP_NEGATIVE");
        }
        if model.pressure.form == PressureForm::Symmetric {
            d.flag("PRESSURE_SYMMETRIC");
        }
        match &model.viscosity {
            Some(Viscosity::Mueller { kernel, .. }) => {
                d.flag("VISCOSITY");
                d.flag("VISCOSITY_MUELLER");
                d.flag(&format!("VISCOSITY_{}", kernel_def(kernel.kind())));
            }
            Some(Viscosity::Morris { .. }) => {
                d.flag("VISCOSITY");
                d.flag("VISCOSITY_MORRIS");
            }
            Some(Viscosity::Monaghan { .. }) => {
                d.flag("VISCOSITY");
                d.flag("VISCOSITY_MONAGHAN");
            }
            None => {}
        }
        if model.gravity.is_some() {
            d.flag("GRAVITY");
        }
        if model.domain.is_periodic() {
            d.flag("PERIODIC");
        }
        match model.walls.kind {
            WallKind::None => {}
            WallKind::Penalty { .. } => d.flag("WALLS_PENALTY"),
            WallKind::DensityMap { .. } => d.flag("WALLS_DENSITY_MAP"),
        }
        if model.walls.friction.is_some() {
            d.flag("WALL_FRICTION");
        }
        if model.walls.no_slip.is_some() {
            d.flag("WALL_NO_SLIP");
        }
        if model.walls.guard_margin.is_some() {
            d.flag("GUARD");
        }
        if matches!(model.time_step, TimeStepping::Cfl { .. })
            && matches!(model.scheme, SchemeKind::Wcsph | SchemeKind::Dfsph(_))
        {
            d.flag("CFL");
        }
        if model.damping.is_some() {
            d.flag("DAMPING");
        }
        if let Some(c) = &model.density.continuity {
            d.flag("CONTINUITY");
            if c.dissipative {
                d.flag("DISSIPATIVE");
            }
            // The CFL step's diffusion limit (`sph_core::diffusion_time_step`).
            if c.diffusion > T::zero() && matches!(model.time_step, TimeStepping::Cfl { .. }) {
                d.flag("DIFFUSION_LIMIT");
            }
        }
        let fields = model.scheme.carried_fields();
        if fields > 0 {
            d.flag("CARRIED");
            d.set("CARRIED_FIELDS", fields as u32);
        }
        if let SchemeKind::Dfsph(cfg) = model.scheme {
            d.flag("DFSPH");
            if cfg.tension {
                d.flag("TENSION");
            }
            if model.dfsph_source_centred() {
                d.flag("SOURCE_CENTRED");
            }
        }
        if model.shifting.is_some() {
            d.flag("SHIFTING");
            // DFSPH's density solve reads the shifts (`dfsph/rate.wgsl`).
            if model.dfsph_source_shifted() {
                d.flag("SHIFTED_SOURCE");
            }
        }
        d
    }

    /// The defs every shader of dimension `D` has: `DIM` and `WG`.
    #[must_use]
    pub fn base<const D: usize>() -> Self {
        sph_core::constants::assert_dimension::<D>();
        let mut d = Self::default();
        d.defs.insert("DIM".into(), D as u32);
        d.defs.insert("WG".into(), WORKGROUP_SIZE);
        d
    }

    /// The defs of `pass`: these, with `GROUP` for a pass of one iterated
    /// group.
    #[must_use]
    pub fn for_pass(&self, pass: Pass) -> Self {
        let mut d = self.clone();
        if let Pass::IterationCheck(group) | Pass::DfStart(group) = pass {
            d.set("GROUP", group);
        }
        d
    }

    /// Turns the option `name` on.
    pub fn flag(&mut self, name: &str) {
        if !self.flags.iter().any(|f| f == name) {
            self.flags.push(name.to_owned());
            self.flags.sort();
        }
    }

    /// Sets the numeric def `name`.
    pub fn set(&mut self, name: &str, value: u32) {
        self.defs.insert(name.to_owned(), value);
    }

    /// Whether option `name` is on.
    #[must_use]
    pub fn has(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }

    fn to_naga_oil(&self) -> HashMap<String, ShaderDefValue> {
        let mut m: HashMap<String, ShaderDefValue> = self
            .defs
            .iter()
            .map(|(k, &v)| {
                // DIM is compared with integer literals (`#if DIM == 2`).
                let value = i32::try_from(v).map_or(ShaderDefValue::UInt(v), ShaderDefValue::Int);
                (k.clone(), value)
            })
            .collect();
        for f in &self.flags {
            m.insert(f.clone(), ShaderDefValue::Bool(true));
        }
        m
    }
}

/// A kernel's name in shader defs.
fn kernel_def(kind: KernelKind) -> &'static str {
    match kind {
        KernelKind::Spiky => "SPIKY",
        KernelKind::Poly6 => "POLY6",
        KernelKind::Viscosity => "VISCOSITY",
        KernelKind::CubicSpline => "CUBIC_SPLINE",
        KernelKind::WendlandC2 => "WENDLAND_C2",
    }
}

/// The composer holding every module of `shaders/` and one scene's
/// generated geometry.
pub struct ShaderLibrary {
    composer: Composer,
    geometry: String,
}

impl std::fmt::Debug for ShaderLibrary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "ShaderLibrary({} bytes of geometry)",
            self.geometry.len()
        )
    }
}

impl ShaderLibrary {
    /// The library for a scene whose container is `geometry`, in dimension
    /// `D`.
    pub fn new<const D: usize>(geometry: &SdfSpec) -> Result<Self, ShaderError> {
        let mut composer = Composer::default();
        let generated = geometry_wgsl::module::<D>(geometry);
        let add = |composer: &mut Composer, file: &str, source: &str| {
            composer
                .add_composable_module(ComposableModuleDescriptor {
                    source,
                    file_path: file,
                    ..Default::default()
                })
                .map(|_| ())
                .map_err(|e| ShaderError {
                    file: file.to_owned(),
                    report: e.emit_to_string(composer),
                })
        };
        for (file, source) in MODULES {
            add(&mut composer, file, source)?;
        }
        add(&mut composer, "sph::geometry (generated)", &generated)?;
        for (file, source) in AFTER_GEOMETRY {
            add(&mut composer, file, source)?;
        }
        Ok(Self {
            composer,
            geometry: generated,
        })
    }

    /// The generated geometry module's text.
    #[must_use]
    pub fn geometry(&self) -> &str {
        &self.geometry
    }

    /// The validated naga module of `pass` with `defs`.
    pub fn compose(&mut self, pass: Pass, defs: &ShaderDefs) -> Result<naga::Module, ShaderError> {
        let (file, source) = pass.source();
        self.compose_source(file, source, defs)
    }

    /// The validated naga module of the entry shader `source` (named
    /// `file` in reports) with `defs`.
    pub fn compose_source(
        &mut self,
        file: &str,
        source: &str,
        defs: &ShaderDefs,
    ) -> Result<naga::Module, ShaderError> {
        let module = self
            .composer
            .make_naga_module(NagaModuleDescriptor {
                source,
                file_path: file,
                shader_defs: defs.to_naga_oil(),
                ..Default::default()
            })
            .map_err(|e| ShaderError {
                file: file.to_owned(),
                report: e.emit_to_string(&self.composer),
            })?;
        // naga_oil validates as it composes; validate again with every
        // check on, as the device will.
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .map_err(|e| ShaderError {
            file: file.to_owned(),
            report: format!("{e:?}"),
        })?;
        Ok(module)
    }
}

/// One resource a composed shader binds (group 0): its binding number and
/// how it is accessed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BindingUse {
    /// The binding number.
    pub binding: u32,
    /// Uniform, read-only or read-write storage.
    pub kind: crate::pipelines::Binding,
}

/// The bindings entry point `entry` of a composed module uses (naga_oil
/// keeps the globals of whole imported modules; only those the entry
/// reaches are bound), sorted by number; an error naming a binding outside
/// group 0 or declared twice.
pub fn bindings_of(
    module: &naga::Module,
    entry: &str,
    file: &str,
) -> Result<Vec<BindingUse>, ShaderError> {
    use crate::pipelines::Binding;
    let err = |report: String| ShaderError {
        file: file.to_owned(),
        report,
    };
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(module)
    .map_err(|e| err(format!("{e:?}")))?;
    let index = module
        .entry_points
        .iter()
        .position(|e| e.name == entry)
        .ok_or_else(|| err(format!("no entry point `{entry}`")))?;
    let uses = info.get_entry_point(index);
    let mut out: Vec<BindingUse> = Vec::new();
    for (handle, var) in module.global_variables.iter() {
        let Some(rb) = &var.binding else { continue };
        if uses[handle].is_empty() {
            continue;
        }
        if rb.group != 0 {
            return Err(err(format!(
                "{:?} is in bind group {}; every binding is in group 0",
                var.name, rb.group
            )));
        }
        let kind = match var.space {
            naga::AddressSpace::Uniform => Binding::Uniform,
            naga::AddressSpace::Storage { access } => {
                if access.contains(naga::StorageAccess::STORE) {
                    Binding::Storage
                } else {
                    Binding::ReadOnly
                }
            }
            other => {
                return Err(err(format!(
                    "{:?} is bound in address space {other:?}",
                    var.name
                )));
            }
        };
        if out.iter().any(|b| b.binding == rb.binding) {
            return Err(err(format!(
                "binding {} is declared twice (two modules give it different access)",
                rb.binding
            )));
        }
        out.push(BindingUse {
            binding: rb.binding,
            kind,
        });
    }
    out.sort_by_key(|b| b.binding);
    Ok(out)
}
