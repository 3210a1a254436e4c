//! Contract (issue 15, point 8): whatever a scene file holds and whatever
//! `--set` says, `sph run`'s scene pipeline (`sph_cli::load_scene`: parse,
//! overrides, validation) returns a scene or an error message, never a
//! panic; and a scene it accepts builds a serial solver that takes a step
//! or returns an error, never a panic. The property-test side of the fuzz
//! targets in `fuzz/` (run for longer by `scripts/fuzz.sh`): documents made
//! of the built-in scenes' own keys with hostile values, mutated built-in
//! scenes, and overrides of every key.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use proptest::prelude::*;
use sph::{AnySolver, Backend, Precision, SolverBuilder};

/// Every dotted path of the built-in scenes (`physics.eos.stiffness`,
/// `fluid[0].counts`), the keys a hostile document is made of.
fn keys() -> Vec<String> {
    let mut out: Vec<String> = sph::scenes::BUILTIN
        .iter()
        .flat_map(|(_, text)| leaves(text).into_iter().map(|(k, _)| k))
        .collect();
    out.sort();
    out.dedup();
    out
}

/// Every leaf of a scene's text: (dotted path, value).
fn leaves(text: &str) -> Vec<(String, toml::Value)> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<(String, toml::Value)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, x) in t {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&p, x, out);
                }
            }
            toml::Value::Array(a) if a.iter().all(toml::Value::is_table) && !a.is_empty() => {
                for (i, x) in a.iter().enumerate() {
                    walk(&format!("{prefix}[{i}]"), x, out);
                }
            }
            _ => out.push((prefix.to_owned(), v.clone())),
        }
    }
    let mut out = Vec::new();
    walk("", &toml::from_str::<toml::Value>(text).unwrap(), &mut out);
    out
}

/// An override of one of `text`'s own keys: mostly its value scaled (a
/// plausible change), else a hostile value or garbage.
fn plausible_override(text: &'static str) -> impl Strategy<Value = String> {
    let scaled = (prop::sample::select(leaves(text)), 0.5f64..2.0).prop_map(|((k, v), f)| {
        let v = match v {
            toml::Value::Float(x) => toml::Value::Float(x * f),
            toml::Value::Integer(n) => toml::Value::Integer(((n as f64) * f).round() as i64),
            other => other,
        };
        format!("{k}={v}")
    });
    prop_oneof![
        4 => scaled,
        1 => override_arg(leaves(text).into_iter().map(|(k, _)| k).collect()),
    ]
}

/// TOML values that scenes must survive: zero, negative, huge, tiny, not
/// finite, wrong types, long arrays, nested tables, empty strings.
fn value() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        Just("0".to_owned()),
        Just("-1".to_owned()),
        Just("1e300".to_owned()),
        Just("-1e-300".to_owned()),
        Just("nan".to_owned()),
        Just("inf".to_owned()),
        Just("-inf".to_owned()),
        Just("18446744073709551615".to_owned()),
        Just("9223372036854775807".to_owned()),
        Just("\"\"".to_owned()),
        Just("true".to_owned()),
        Just("\"spiky\"".to_owned()),
        Just("\"none\"".to_owned()),
        Just("{ type = \"none\" }".to_owned()),
        Just("{ type = \"union\", of = [] }".to_owned()),
        Just("[]".to_owned()),
        (-1e3f64..1e3).prop_map(|x| format!("{x:e}")),
        (0u64..100_000).prop_map(|n| n.to_string()),
        "[a-z-]{0,12}".prop_map(|s| format!("\"{s}\"")),
    ];
    leaf.prop_recursive(2, 8, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(|v| format!("[{}]", v.join(", "))),
            prop::collection::vec(("[a-z_]{1,8}", inner), 0..3).prop_map(|kv| {
                let body: Vec<String> = kv.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                format!("{{ {} }}", body.join(", "))
            }),
        ]
    })
}

/// `--set` arguments: a real key (or garbage) with a value (or garbage).
fn override_arg(keys: Vec<String>) -> impl Strategy<Value = String> {
    let key = prop_oneof![
        4 => prop::sample::select(keys),
        1 => "[a-z.\\[\\]0-9]{0,16}",
    ];
    let raw = prop_oneof![
        4 => value(),
        1 => "[ -~]{0,16}",
    ];
    (key, raw, any::<bool>()).prop_map(|(k, v, eq)| if eq { format!("{k}={v}") } else { k })
}

fn seed_2() -> &'static str {
    sph::scenes::builtin("seed-2").unwrap()
}

/// A built-in scene's text with one key's value replaced, one line
/// dropped, or a byte changed.
fn mutated_builtin() -> impl Strategy<Value = String> {
    let scenes: Vec<&'static str> = sph::scenes::BUILTIN.iter().map(|(_, t)| *t).collect();
    (
        prop::sample::select(scenes),
        0usize..200,
        value(),
        0u8..4,
        any::<u8>(),
    )
        .prop_map(|(text, at, v, how, byte)| {
            let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
            let k = at % lines.len();
            match how {
                0 => {
                    if let Some((key, _)) = lines[k].split_once('=') {
                        lines[k] = format!("{key}= {v}");
                    }
                }
                1 => {
                    lines.remove(k);
                }
                2 => {
                    let mut bytes = lines[k].clone().into_bytes();
                    if !bytes.is_empty() {
                        let i = usize::from(byte) % bytes.len();
                        bytes[i] = byte % 128;
                    }
                    lines[k] = String::from_utf8_lossy(&bytes).into_owned();
                }
                _ => lines.insert(k, format!("junk_{byte} = {v}")),
            }
            lines.join("\n")
        })
}

/// A document built from real keys with hostile values.
fn document(keys: Vec<String>) -> impl Strategy<Value = String> {
    prop::collection::vec(override_arg(keys), 0..12).prop_map(|sets| {
        // Start from the smallest scene's table and apply the pairs as
        // assignments, written out as a document.
        let mut table: toml::Table =
            toml::from_str(sph::scenes::builtin("seed-1").unwrap()).unwrap();
        for s in &sets {
            if let Some((k, v)) = s.split_once('=')
                && let Ok(t) = toml::from_str::<toml::Table>(&format!("v = {v}"))
                && let Some(v) = t.get("v")
                && !k.contains('[')
            {
                let mut cur = &mut table;
                let parts: Vec<&str> = k.split('.').collect();
                for p in &parts[..parts.len() - 1] {
                    let entry = cur
                        .entry((*p).to_owned())
                        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                    match entry.as_table_mut() {
                        Some(t) => cur = t,
                        None => return toml::to_string(&table).unwrap_or_default(),
                    }
                }
                cur.insert(parts[parts.len() - 1].to_owned(), v.clone());
            }
        }
        toml::to_string(&table).unwrap_or_default()
    })
}

/// Scenes larger than this are refused before validation, as `sph run`'s
/// memory check would refuse the largest.
const MAX_PARTICLES: u64 = 100_000;

/// A scene the pipeline accepted builds and steps, or errs: never panics.
/// Small scenes only (the property is about the input, not the size).
fn builds_and_steps(scene: &sph::core::scene::Scene) {
    if scene.particle_count() > 4_000 || scene.time.duration > 1e6 {
        return;
    }
    // Nor steps of millions of pairs (validation allows supports of up to
    // MAX_NEIGHBOURS lattice neighbours).
    let pairs = scene.particle_count() as f64 * scene.lattice_neighbours().unwrap_or(0.0);
    if pairs > 2e6 || !pairs.is_finite() {
        return;
    }
    let Ok(solver) = SolverBuilder::new(Backend::Serial, Precision::F64).build_any(scene) else {
        return;
    };
    match solver {
        AnySolver::D2(mut s) => {
            let _ = s.step();
        }
        AnySolver::D3(mut s) => {
            let _ = s.step();
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn any_document_of_scene_keys_is_a_scene_or_an_error(doc in document(keys())) {
        if let Ok(scene) = sph_cli::load_scene("doc.toml", &doc, &[], MAX_PARTICLES) {
            builds_and_steps(&scene);
        }
    }

    #[test]
    fn any_mutated_builtin_scene_is_a_scene_or_an_error(text in mutated_builtin()) {
        if let Ok(scene) = sph_cli::load_scene("mutated.toml", &text, &[], MAX_PARTICLES) {
            builds_and_steps(&scene);
        }
    }

    #[test]
    fn any_overrides_give_a_scene_or_an_error(
        sets in prop::collection::vec(plausible_override(seed_2()), 1..4),
        hostile in prop::collection::vec(override_arg(keys()), 0..2),
    ) {
        let all: Vec<String> = sets.into_iter().chain(hostile).collect();
        if let Ok(scene) = sph_cli::load_scene("seed-2", seed_2(), &all, MAX_PARTICLES) {
            builds_and_steps(&scene);
        }
    }

    #[test]
    fn any_text_is_a_scene_or_an_error(text in "[ -~\\n]{0,200}") {
        let _ = sph_cli::load_scene("text.toml", &text, &[], MAX_PARTICLES);
    }
}

/// The strategies reach both sides: some inputs are accepted (and so are
/// built and stepped), some refused. Without this, a strategy whose every
/// case fails to parse would test nothing.
#[test]
fn the_strategies_reach_accepted_and_refused_scenes() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let tally = |name: &str, texts: Vec<(String, Vec<String>)>| {
        let accepted = texts
            .iter()
            .filter(|(t, sets)| sph_cli::load_scene("t.toml", t, sets, MAX_PARTICLES).is_ok())
            .count();
        eprintln!("{name}: {accepted} of {} accepted", texts.len());
        assert!(
            accepted > 0 && accepted < texts.len(),
            "{name}: {accepted} of {} accepted",
            texts.len()
        );
    };
    let docs = document(keys());
    let texts = (0..200)
        .map(|_| (docs.new_tree(&mut runner).unwrap().current(), Vec::new()))
        .collect();
    tally("documents", texts);
    let mutated = mutated_builtin();
    let texts = (0..200)
        .map(|_| (mutated.new_tree(&mut runner).unwrap().current(), Vec::new()))
        .collect();
    tally("mutated built-ins", texts);
    let sets = prop::collection::vec(plausible_override(seed_2()), 1..4);
    let texts = (0..200)
        .map(|_| {
            (
                seed_2().to_owned(),
                sets.new_tree(&mut runner).unwrap().current(),
            )
        })
        .collect();
    tally("overrides", texts);
}
