//! `sph render`: PNG frames and an animated GIF of a run directory.
//!
//! 2D: particles as anti-aliased discs coloured through a perceptual colour
//! map (viridis), a colour bar with its range, and the container drawn from
//! its SDF (solid shaded, wall as a line). 3D: a perspective camera framing
//! the container, particles depth-sorted as shaded discs, and the container's
//! surface sampled from its SDF as a faint point shell.

mod camera;
mod colour;
mod draw2d;
mod draw3d;
mod font;
mod frames;

use crate::cli::{ColorArg, RenderArgs};
use crate::error::{CliError, input};
use crate::output::write_atomic;
use frames::Frame;
use sph::core::scene::Scene;
use std::path::{Path, PathBuf};

/// A rendered image: RGBA8, opaque.
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The pixmap.
    pub pixmap: tiny_skia::Pixmap,
}

/// Runs `sph render`.
pub fn render(args: &RenderArgs) -> Result<(), CliError> {
    let run = &args.run_dir;
    let scene_path = run.join("scene.toml");
    let text = std::fs::read_to_string(&scene_path).map_err(|e| {
        input(format!(
            "{}: not a run directory (cannot read scene.toml: {e}); give the --out of an `sph run`",
            run.display()
        ))
    })?;
    let scene =
        Scene::from_toml_str(&text).map_err(|e| input(format!("{}: {e}", scene_path.display())))?;
    let frames = frames::read_series(run)?;
    if frames.is_empty() {
        return Err(input(format!(
            "{}: frames.pvd lists no frames",
            run.display()
        )));
    }
    let (png_dir, gif_path) = outputs(run, args.out.as_deref());
    std::fs::create_dir_all(&png_dir).map_err(|e| {
        input(format!(
            "--out {}: cannot create it: {e}",
            png_dir.display()
        ))
    })?;
    let (width, height) = parse_size(&args.size)?;
    let values: Vec<Vec<f64>> = frames.iter().map(|f| quantity(f, args.color)).collect();
    let range = colour::Range::of(values.iter().flatten().copied());
    let images: Vec<Image> = match scene.dimension {
        2 => {
            let view = draw2d::View::new(&scene, &frames, width, height)?;
            frames
                .iter()
                .zip(&values)
                .map(|(f, v)| view.draw(f, v, &range))
                .collect::<Result<_, _>>()?
        }
        _ => {
            let view = draw3d::View::new(&scene, &frames, width, height, args)?;
            frames
                .iter()
                .zip(&values)
                .map(|(f, v)| view.draw(f, v, &range))
                .collect::<Result<_, _>>()?
        }
    };
    for (k, img) in images.iter().enumerate() {
        let path = png_dir.join(format!("frame_{k:06}.png"));
        let png = img
            .pixmap
            .encode_png()
            .map_err(|e| CliError::Run(format!("cannot encode {}: {e}", path.display())))?;
        write_atomic(&path, &png)
            .map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))?;
    }
    let gif = encode_gif(&images)?;
    write_atomic(&gif_path, &gif)
        .map_err(|e| CliError::Run(format!("cannot write {}: {e}", gif_path.display())))?;
    if !args.quiet {
        crate::note(&format!(
            "{} frames: PNG in {}, GIF {}",
            images.len(),
            png_dir.display(),
            gif_path.display()
        ));
    }
    Ok(())
}

/// PNG directory and GIF path for `--out` (a `.gif` file or a directory).
fn outputs(run: &Path, out: Option<&Path>) -> (PathBuf, PathBuf) {
    match out {
        Some(p) if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("gif")) => {
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "render".into());
            let dir = p
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
            (dir.join(format!("{stem}_frames")), p.to_path_buf())
        }
        Some(dir) => (dir.to_path_buf(), dir.join("animation.gif")),
        None => (run.join("render"), run.join("render").join("animation.gif")),
    }
}

fn parse_size(s: &str) -> Result<(u32, u32), CliError> {
    let bad = || {
        input(format!(
            "--size {s}: expected WIDTHxHEIGHT with each in 64..=4096, e.g. 800x600"
        ))
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if (64..=4096).contains(&w) && (64..=4096).contains(&h) {
        Ok((w, h))
    } else {
        Err(bad())
    }
}

fn quantity(f: &Frame, c: ColorArg) -> Vec<f64> {
    match c {
        ColorArg::Speed => f
            .velocities
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .collect(),
        ColorArg::Density => f.densities.clone(),
        ColorArg::Pressure => f.pressures.clone(),
    }
}

/// An animated GIF (25 frames per second, looping).
fn encode_gif(images: &[Image]) -> Result<Vec<u8>, CliError> {
    let err = |e: gif::EncodingError| CliError::Run(format!("cannot encode the GIF: {e}"));
    let mut out = Vec::new();
    {
        let first = &images[0];
        let mut enc = gif::Encoder::new(&mut out, first.width as u16, first.height as u16, &[])
            .map_err(err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(err)?;
        for img in images {
            let mut rgba = img.pixmap.data().to_vec();
            let mut frame =
                gif::Frame::from_rgba_speed(img.width as u16, img.height as u16, &mut rgba, 10);
            frame.delay = 4;
            enc.write_frame(&frame).map_err(err)?;
        }
    }
    Ok(out)
}
