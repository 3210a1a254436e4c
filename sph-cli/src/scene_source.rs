//! Where a scene comes from: a built-in name or a TOML file, with `--set`
//! overrides, parsed and validated with located messages.

use crate::error::{CliError, input};
use crate::locate::locate;
use crate::overrides::apply_set;
use crate::toml_error::{describe, field_with_value};
use sph::core::scene::Scene;
use std::path::Path;

/// A scene ready to run, with where it came from.
#[derive(Debug)]
pub struct Loaded {
    /// The validated scene, overrides applied.
    pub scene: Scene,
}

/// Prints every built-in scene with its description.
#[allow(clippy::print_stdout)] // the command's output
pub fn list_scenes() {
    for (name, text) in sph::scenes::BUILTIN {
        let description = Scene::from_toml_str(text)
            .map(|s| s.description)
            .unwrap_or_default();
        println!("{name:24} {description}");
    }
}

/// Resolves `arg` (a built-in name or a file), applies `sets`, parses and
/// validates.
pub fn load(arg: &str, sets: &[String]) -> Result<Loaded, CliError> {
    load_checked(arg, sets, &|_| Ok(()))
}

/// [`load`], with `before_validation` run on the parsed scene before it is
/// validated (validation walks every particle: a check of the scene's size
/// goes first).
pub fn load_checked(
    arg: &str,
    sets: &[String],
    before_validation: &dyn Fn(&Scene) -> Result<(), CliError>,
) -> Result<Loaded, CliError> {
    let (origin, text) = if let Some(text) = sph::scenes::builtin(arg) {
        (format!("built-in scene `{arg}`"), text.to_owned())
    } else if Path::new(arg).is_file() {
        let bytes =
            std::fs::read(arg).map_err(|e| input(format!("cannot read scene file {arg}: {e}")))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let valid = String::from_utf8_lossy(&e.as_bytes()[..at]).into_owned();
            let (line, col) = crate::locate::line_col(&valid, at);
            input(format!(
                "{arg}: not UTF-8 text: the byte at offset {at} (line {line}, column {col}) is not valid UTF-8; \
                 save the scene file as UTF-8"
            ))
        })?;
        (arg.to_owned(), text)
    } else {
        let names: Vec<_> = sph::scenes::names().collect();
        return Err(input(format!(
            "unknown scene `{arg}`: it is neither a built-in scene nor a file.\nBuilt-in scenes: {}",
            names.join(", ")
        )));
    };
    load_text(&origin, &text, sets, before_validation)
}

/// [`load_checked`] of a scene file's `text`, named `origin` in messages.
pub fn load_text(
    origin: &str,
    text: &str,
    sets: &[String],
    before_validation: &dyn Fn(&Scene) -> Result<(), CliError>,
) -> Result<Loaded, CliError> {
    let described = |e: toml::de::Error| input(describe(origin, text, &e));
    let scene: Scene = if sets.is_empty() {
        toml::from_str(text).map_err(described)?
    } else {
        let mut table: toml::Table = toml::from_str(text).map_err(described)?;
        for s in sets {
            apply_set(&mut table, s)?;
        }
        let joined = sets.join(" ");
        let doc = toml::Value::Table(table);
        doc.clone().try_into().map_err(|e: toml::de::Error| {
            let message = e.message().trim_end().to_owned();
            match field_with_value(&doc, &message) {
                Some(path) => input(format!("{origin} with --set {joined}: {path}: {message}")),
                None => input(format!("{origin} with --set {joined}: {message}")),
            }
        })?
    };
    before_validation(&scene)?;
    if let Err(problems) = scene.validate() {
        let mut lines = vec![format!("{origin}: invalid scene:")];
        for p in &problems.0 {
            let at = if sets.iter().any(|s| {
                s.split('=')
                    .next()
                    .is_some_and(|k| p.path.starts_with(k.trim()))
            }) {
                "set on the command line".to_owned()
            } else {
                match locate(text, &p.path) {
                    Some((line, col)) => format!("line {line}, column {col}"),
                    None => "not in the file (a default)".to_owned(),
                }
            };
            lines.push(format!("  {} ({at}): {}", p.path, p.message));
        }
        return Err(input(lines.join("\n")));
    }
    Ok(Loaded { scene })
}
