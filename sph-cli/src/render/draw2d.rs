//! 2D images: container from the SDF, particles as discs, colour bar.

use super::Image;
use super::colour::Range;
use super::font::{draw_text, number};
use super::frames::Frame;
use crate::error::{CliError, input};
use nalgebra::Vector2;
use sph::core::geometry::{Sdf, SdfTree};
use sph::core::scene::Scene;
use tiny_skia::{FillRule, IntSize, Paint, PathBuilder, Pixmap, Rect, Transform};

/// Pixels kept on the right for the colour bar.
const BAR: u32 = 90;

/// The fixed framing of a 2D run: world window, scale, drawn container.
pub struct View {
    x0: f64,
    y1: f64,
    scale: f64,
    width: u32,
    height: u32,
    radius_px: f32,
    background: Vec<u8>,
}

/// Bounding box `(min, max)` of points.
fn bbox(points: impl Iterator<Item = [f64; 2]>) -> Option<([f64; 2], [f64; 2])> {
    points.fold(None, |acc, p| {
        Some(match acc {
            None => (p, p),
            Some((lo, hi)) => (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            ),
        })
    })
}

impl View {
    /// Frames every particle of every frame and the walls near them.
    pub fn new(scene: &Scene, frames: &[Frame], width: u32, height: u32) -> Result<Self, CliError> {
        let sdf: SdfTree<f64, 2> = scene
            .boundary
            .geometry
            .build()
            .map_err(|e| input(format!("scene.toml: {e}")))?;
        let (mut lo, mut hi) = bbox(
            frames
                .iter()
                .flat_map(|f| f.positions.iter().map(|p| [p[0], p[1]])),
        )
        .ok_or_else(|| input("the frames hold no particles"))?;
        let pad = (0.1 * (hi[0] - lo[0]).max(hi[1] - lo[1])).max(scene.physics.smoothing_length);
        for k in 0..2 {
            lo[k] -= pad;
            hi[k] += pad;
        }
        // Walls within three times the particles' extent join the window, so
        // the container is drawn whole where it is near.
        let (c, half) = (
            [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])],
            [1.5 * (hi[0] - lo[0]), 1.5 * (hi[1] - lo[1])],
        );
        let n = 240;
        let cell = (2.0 * half[0] / n as f64).max(2.0 * half[1] / n as f64);
        let walls = (0..n * n).filter_map(|k| {
            let p = [
                c[0] - half[0] + (k % n) as f64 * 2.0 * half[0] / n as f64,
                c[1] - half[1] + (k / n) as f64 * 2.0 * half[1] / n as f64,
            ];
            (sdf.distance(&Vector2::from(p)).abs() < cell).then_some(p)
        });
        if let Some((wl, wh)) = bbox(walls) {
            for k in 0..2 {
                lo[k] = lo[k].min(wl[k] - cell);
                hi[k] = hi[k].max(wh[k] + cell);
            }
        }
        let plot_w = f64::from(width.saturating_sub(BAR + 20).max(32));
        let plot_h = f64::from(height.saturating_sub(40).max(32));
        let scale = (plot_w / (hi[0] - lo[0])).min(plot_h / (hi[1] - lo[1]));
        // Centre the window in the plot area.
        let extra_x = plot_w / scale - (hi[0] - lo[0]);
        let extra_y = plot_h / scale - (hi[1] - lo[1]);
        let x0 = lo[0] - 0.5 * extra_x - 10.0 / scale;
        let y1 = hi[1] + 0.5 * extra_y + 20.0 / scale;
        let mut background = vec![0u8; (width * height * 4) as usize];
        for py in 0..height {
            for px in 0..width {
                let w = Vector2::new(
                    x0 + (f64::from(px) + 0.5) / scale,
                    y1 - (f64::from(py) + 0.5) / scale,
                );
                let phi = sdf.distance(&w) * scale;
                let g = if phi.abs() < 1.2 {
                    70
                } else if phi < 0.0 {
                    210
                } else {
                    255
                };
                let i = ((py * width + px) * 4) as usize;
                background[i..i + 4].copy_from_slice(&[g, g, g, 255]);
            }
        }
        let radius = 0.45
            * scene
                .fluid
                .first()
                .map_or(scene.physics.smoothing_length, |b| {
                    b.spacing.min(scene.physics.smoothing_length)
                });
        Ok(Self {
            x0,
            y1,
            scale,
            width,
            height,
            radius_px: ((radius * scale) as f32).max(1.0),
            background,
        })
    }

    fn to_px(&self, p: &[f64; 3]) -> (f32, f32) {
        (
            ((p[0] - self.x0) * self.scale) as f32,
            ((self.y1 - p[1]) * self.scale) as f32,
        )
    }

    /// Draws one frame.
    pub fn draw(&self, frame: &Frame, values: &[f64], range: &Range) -> Result<Image, CliError> {
        let size = IntSize::from_wh(self.width, self.height).ok_or_else(|| input("image size"))?;
        let mut pixmap =
            Pixmap::from_vec(self.background.clone(), size).ok_or_else(|| input("image size"))?;
        let mut paint = Paint {
            anti_alias: true,
            ..Paint::default()
        };
        for (p, v) in frame.positions.iter().zip(values) {
            let (x, y) = self.to_px(p);
            let c = range.colour(*v);
            paint.set_color_rgba8(c[0], c[1], c[2], 255);
            fill_disc(&mut pixmap, &paint, x, y, self.radius_px);
        }
        Ok(finish(pixmap, range, frame.time))
    }
}

/// Fills a disc of radius `r` pixels at (x, y).
pub fn fill_disc(pixmap: &mut Pixmap, paint: &Paint<'_>, x: f32, y: f32, r: f32) {
    if let Some(path) = PathBuilder::from_circle(x, y, r) {
        pixmap.fill_path(&path, paint, FillRule::Winding, Transform::identity(), None);
    }
}

/// Adds the colour bar and the time, and wraps the image.
pub fn finish(mut pixmap: Pixmap, range: &Range, time: f64) -> Image {
    let (width, height) = (pixmap.width(), pixmap.height());
    colour_bar(&mut pixmap, range, width, height);
    draw_text(
        &mut pixmap,
        10.0,
        8.0,
        &format!("t={}", number(time)),
        2.0,
        [0, 0, 0],
    );
    Image {
        width,
        height,
        pixmap,
    }
}

/// A vertical bar of the colour map with its range written at both ends.
pub fn colour_bar(pixmap: &mut Pixmap, range: &Range, width: u32, height: u32) {
    let x = (width - BAR + 20) as f32;
    let (top, bottom) = (30.0f32, height as f32 - 30.0);
    let mut paint = Paint::default();
    let rows = (bottom - top).max(1.0) as u32;
    for r in 0..rows {
        let t = 1.0 - f64::from(r) / f64::from(rows.max(2) - 1);
        let c = range.colour(range.lo + t * (range.hi - range.lo));
        paint.set_color_rgba8(c[0], c[1], c[2], 255);
        if let Some(rect) = Rect::from_xywh(x, top + r as f32, 16.0, 1.0) {
            pixmap.fill_rect(rect, &paint, Transform::identity(), None);
        }
    }
    draw_text(
        pixmap,
        x - 10.0,
        top - 14.0,
        &number(range.hi),
        2.0,
        [0, 0, 0],
    );
    draw_text(
        pixmap,
        x - 10.0,
        bottom + 4.0,
        &number(range.lo),
        2.0,
        [0, 0, 0],
    );
}
