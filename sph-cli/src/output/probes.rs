//! `probes.csv`: the probes' readings, one row per sample.

use sph::core::probes::ProbeReading;
use sph::core::scene::{ProbeSpec, Scene};
use std::fmt::Write;

/// The file's header: `#` lines naming the scene, the backend and each
/// probe's kind, position and units, then the column names: `time`,
/// `step`, and per pressure probe `NAME` (Pa) and `NAME_fraction`, per
/// height gauge `NAME` (m).
#[must_use]
pub fn header(scene: &Scene, backend: &str, precision: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# sph probes of scene {:?} on {backend} {precision}; each row is the state after step `step`, at `time` s.",
        scene.name
    );
    let at = |x: &[f64]| {
        let parts: Vec<String> = x.iter().map(|v| format!("{v}")).collect();
        format!("({})", parts.join(", "))
    };
    let mut columns = vec!["time".to_owned(), "step".to_owned()];
    for probe in &scene.probes {
        match probe {
            ProbeSpec::Pressure { name, position } => {
                let _ = writeln!(
                    out,
                    "# {name}: pressure at {} m; {name} in Pa (Shepard-interpolated, with the hydrostatic head to the point; 0 where dry), {name}_fraction the covered fraction (about 1 in the fluid, 1/2 on a flat wall).",
                    at(position)
                );
                columns.push(name.clone());
                columns.push(format!("{name}_fraction"));
            }
            ProbeSpec::Height {
                name,
                position,
                length,
            } => {
                let _ = writeln!(
                    out,
                    "# {name}: height gauge from {} m, {length} m up against gravity; {name} in m above its foot (where the fluid fraction falls to 1/2).",
                    at(position)
                );
                columns.push(name.clone());
            }
        }
    }
    out.push_str(&columns.join(","));
    out.push('\n');
    out
}

/// One row: the time, the step and the readings, each value as the
/// shortest text that reads back to it.
#[must_use]
pub fn row(time: f64, step: u64, readings: &[ProbeReading]) -> String {
    let mut out = format!("{time},{step}");
    for r in readings {
        match *r {
            ProbeReading::Pressure { pressure, fraction } => {
                let _ = write!(out, ",{pressure},{fraction}");
            }
            ProbeReading::Height { height } => {
                let _ = write!(out, ",{height}");
            }
        }
    }
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_follow_the_probes() {
        let mut scene = Scene::from_toml_str(sph::scenes::builtin("seed-1").unwrap()).unwrap();
        scene.probes = vec![
            ProbeSpec::Pressure {
                name: "P1".into(),
                position: vec![0.5, 0.0],
            },
            ProbeSpec::Height {
                name: "H1".into(),
                position: vec![0.5, 0.0],
                length: 0.3,
            },
        ];
        let h = header(&scene, "serial", "f64");
        assert!(h.ends_with("\ntime,step,P1,P1_fraction,H1\n"), "{h}");
        assert!(h.contains("# P1: pressure at (0.5, 0) m"), "{h}");
        assert!(
            h.contains("# H1: height gauge from (0.5, 0) m, 0.3 m up"),
            "{h}"
        );
        let r = row(
            0.25,
            7,
            &[
                ProbeReading::Pressure {
                    pressure: 1500.5,
                    fraction: 0.5,
                },
                ProbeReading::Height { height: 0.125 },
            ],
        );
        assert_eq!(r, "0.25,7,1500.5,0.5,0.125\n");
    }
}
