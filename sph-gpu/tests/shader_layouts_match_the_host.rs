//! Contract: what the shaders and the host share is written twice and
//! agrees, member by member: the `Params` uniform's layout as naga lays out
//! the WGSL struct against the `#[repr(C)]` host struct's offsets; every
//! status word index and code of `shaders/common/status.wgsl` against
//! `sph_gpu::status`; Spalding's constants and iteration count of
//! `shaders/common/walls.wgsl` against `sph_boundaries`. No device needed.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use sph_core::scene::Scene;
use sph_gpu::layout::Params;
use sph_gpu::passes::{NeighbourMode, Pass};
use sph_gpu::shaders::{ShaderDefs, ShaderLibrary};

/// `const NAME: TYPE = VALUE;` lines of a WGSL file, as (name, value text).
fn constants(source: &str) -> Vec<(String, String)> {
    source
        .lines()
        .filter_map(|l| {
            let rest = l.trim().strip_prefix("const ")?;
            let (name, rest) = rest.split_once(':')?;
            let (_, value) = rest.split_once('=')?;
            Some((
                name.trim().to_owned(),
                value.trim().trim_end_matches(';').trim().to_owned(),
            ))
        })
        .collect()
}

fn value(consts: &[(String, String)], name: &str) -> String {
    consts
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v.clone())
        .unwrap_or_else(|| panic!("no constant {name}"))
}

#[test]
fn params_layout_matches_the_wgsl_struct() {
    let scene =
        Scene::from_toml_str(include_str!("../../sph-core/tests/data/minimal_2d.toml")).unwrap();
    let mut library = ShaderLibrary::new::<2>(&scene.boundary.geometry).unwrap();
    let model = sph_core::model::Model::<f32, 2>::new(&scene).unwrap();
    let module = library
        .compose(
            Pass::Forces,
            &ShaderDefs::for_model(&model, NeighbourMode::Lists),
        )
        .unwrap();
    let (members, span) = module
        .types
        .iter()
        .find_map(|(_, ty)| match &ty.inner {
            naga::TypeInner::Struct { members, span }
                if ty.name.as_deref().is_some_and(|n| n.starts_with("Params")) =>
            {
                Some((members.clone(), *span))
            }
            _ => None,
        })
        .expect("the forces pass uses Params");
    let host = Params::offsets();
    assert_eq!(span as usize, size_of::<Params>(), "struct size");
    assert_eq!(members.len(), host.len(), "member count");
    for (m, (name, offset)) in members.iter().zip(&host) {
        assert_eq!(m.name.as_deref(), Some(*name), "member order");
        assert_eq!(m.offset as usize, *offset, "offset of {name}");
    }
}

#[test]
fn status_words_match_the_host() {
    let consts = constants(include_str!("../shaders/common/status.wgsl"));
    for (name, want) in sph_gpu::status::named() {
        let text = value(&consts, name);
        let got: u64 = text.trim_end_matches('u').parse().unwrap();
        assert_eq!(got, want, "{name}");
    }
    let scale: f64 = value(&consts, "DERR_SCALE").parse().unwrap();
    assert_eq!(scale, sph_gpu::status::DERR_SCALE);
}

#[test]
fn spalding_constants_match_the_host() {
    let consts = constants(include_str!("../shaders/common/walls.wgsl"));
    let f = |name: &str| -> f32 { value(&consts, name).parse().unwrap() };
    assert_eq!(f("KAPPA"), sph_boundaries::KAPPA as f32);
    assert_eq!(f("B"), sph_boundaries::B as f32);
    assert_eq!(
        f("E"),
        (-sph_boundaries::KAPPA * sph_boundaries::B).exp() as f32
    );
    let n: u32 = value(&consts, "NEWTON_ITERATIONS")
        .trim_end_matches('u')
        .parse()
        .unwrap();
    assert_eq!(n as usize, sph_boundaries::NEWTON_ITERATIONS);
}
