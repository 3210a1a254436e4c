//! Contract: `sph render` turns a 2D and a 3D run directory into PNG frames
//! of the requested size, one per frame of the run, that are not blank
//! (pixel variance) and show the container (wall pixels in 2D, the sampled
//! shell in 3D), and an animated GIF with one image per frame. Bad input is
//! exit 2.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use crate::common::sph;
use std::path::{Path, PathBuf};

fn run_dir(name: &str, scene: &str, steps: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sph-render-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = sph(&[
        "run",
        scene,
        "--steps",
        steps,
        "--every",
        "10",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    dir
}

/// (width, height, RGBA pixels) of a PNG.
fn png(path: &Path) -> (u32, u32, Vec<u8>) {
    let p = tiny_skia::Pixmap::decode_png(&std::fs::read(path).unwrap()).unwrap();
    (p.width(), p.height(), p.data().to_vec())
}

fn variance(rgba: &[u8]) -> f64 {
    let g: Vec<f64> = rgba
        .chunks_exact(4)
        .map(|p| f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2]))
        .collect();
    let mean = g.iter().sum::<f64>() / g.len() as f64;
    g.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / g.len() as f64
}

fn gif_frames(path: &Path) -> usize {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let mut n = 0;
    while d.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    n
}

#[test]
fn renders_a_2d_run_with_its_container() {
    let dir = run_dir("2d", "seed-1", "40");
    let out = dir.join("anim.gif");
    let o = sph(&[
        "render",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--size",
        "320x240",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pngs: Vec<_> = std::fs::read_dir(dir.join("anim_frames"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(pngs.len(), 5, "frames at steps 0, 10, 20, 30, 40");
    for p in &pngs {
        let (w, h, px) = png(p);
        assert_eq!((w, h), (320, 240));
        assert!(variance(&px) > 100.0, "{} is blank", p.display());
        // The container's wall line is drawn in grey 70.
        let wall = px
            .chunks_exact(4)
            .filter(|c| c[0] == 70 && c[1] == 70 && c[2] == 70)
            .count();
        assert!(wall > 200, "{}: only {wall} wall pixels", p.display());
    }
    assert_eq!(gif_frames(&out), 5);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn renders_a_3d_run_with_its_container() {
    let dir = run_dir("3d", "bowl-3d", "20");
    let o = sph(&[
        "render",
        dir.to_str().unwrap(),
        "--size",
        "300x300",
        "--color",
        "density",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let render = dir.join("render");
    let mut pngs: Vec<_> = std::fs::read_dir(&render)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    pngs.sort();
    assert_eq!(pngs.len(), 3);
    for p in &pngs {
        let (w, h, px) = png(p);
        assert_eq!((w, h), (300, 300));
        assert!(variance(&px) > 50.0, "{} is blank", p.display());
        // The shell: grey, translucent dots over white.
        let shell = px
            .chunks_exact(4)
            .filter(|c| c[0] == c[1] && c[1] == c[2] && c[0] > 150 && c[0] < 250)
            .count();
        assert!(
            shell > 100,
            "{}: container shell not drawn ({shell} px)",
            p.display()
        );
    }
    assert_eq!(gif_frames(&render.join("animation.gif")), 3);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rendering_something_that_is_not_a_run_is_an_input_error() {
    let o = sph(&["render", "/nonexistent/run"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a run directory"));
    let o = sph(&["render", ".", "--size", "10x10"]);
    assert_eq!(o.status.code(), Some(2));
}
