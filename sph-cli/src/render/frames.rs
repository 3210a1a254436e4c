//! Reading a run's frames back from `frames.pvd` and its `.vtp` files.

use crate::error::{CliError, input};
use std::path::Path;

/// One frame, with 3-component vectors (z = 0 in 2D).
pub struct Frame {
    /// Simulated time.
    pub time: f64,
    /// Positions.
    pub positions: Vec<[f64; 3]>,
    /// Velocities.
    pub velocities: Vec<[f64; 3]>,
    /// Densities.
    pub densities: Vec<f64>,
    /// Pressures.
    pub pressures: Vec<f64>,
}

/// Every frame the series lists, in order.
pub fn read_series(run: &Path) -> Result<Vec<Frame>, CliError> {
    let pvd_path = run.join("frames.pvd");
    let pvd = std::fs::read_to_string(&pvd_path).map_err(|e| {
        input(format!(
            "{}: cannot read frames.pvd ({e}); render needs VTK frames: run with --format vtk",
            run.display()
        ))
    })?;
    let doc = roxmltree::Document::parse(&pvd)
        .map_err(|e| input(format!("{}: {e}", pvd_path.display())))?;
    let mut frames = Vec::new();
    for ds in doc.descendants().filter(|n| n.has_tag_name("DataSet")) {
        let (Some(t), Some(file)) = (ds.attribute("timestep"), ds.attribute("file")) else {
            return Err(input(format!(
                "{}: a DataSet lacks timestep or file",
                pvd_path.display()
            )));
        };
        let time = t
            .parse()
            .map_err(|_| input(format!("{}: bad timestep `{t}`", pvd_path.display())))?;
        frames.push(read_vtp(&run.join(file), time)?);
    }
    Ok(frames)
}

fn numbers(node: roxmltree::Node<'_, '_>, path: &Path) -> Result<Vec<f64>, CliError> {
    node.text()
        .unwrap_or("")
        .split_whitespace()
        .map(|s| {
            s.parse::<f64>()
                .map_err(|_| input(format!("{}: `{s}` is not a number", path.display())))
        })
        .collect()
}

fn read_vtp(path: &Path, time: f64) -> Result<Frame, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("cannot read frame {}: {e}", path.display())))?;
    let doc =
        roxmltree::Document::parse(&text).map_err(|e| input(format!("{}: {e}", path.display())))?;
    let array = |name: &str| -> Result<Vec<f64>, CliError> {
        let node = doc
            .descendants()
            .find(|n| n.has_tag_name("DataArray") && n.attribute("Name") == Some(name))
            .ok_or_else(|| input(format!("{}: no `{name}` array", path.display())))?;
        numbers(node, path)
    };
    let triples =
        |v: Vec<f64>| -> Vec<[f64; 3]> { v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect() };
    let frame = Frame {
        time,
        positions: triples(array("Points")?),
        velocities: triples(array("velocity")?),
        densities: array("density")?,
        pressures: array("pressure")?,
    };
    let n = frame.positions.len();
    if frame.velocities.len() != n || frame.densities.len() != n || frame.pressures.len() != n {
        return Err(input(format!(
            "{}: arrays of different lengths",
            path.display()
        )));
    }
    Ok(frame)
}
