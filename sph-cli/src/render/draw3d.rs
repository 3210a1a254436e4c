//! 3D images: perspective, depth-sorted shaded discs, container shell.

use super::Image;
use super::camera::Camera;
use super::colour::Range;
use super::draw2d::{fill_disc, finish};
use super::frames::Frame;
use crate::cli::RenderArgs;
use crate::error::{CliError, input};
use nalgebra::Vector3;
use sph::core::geometry::{Sdf, SdfTree};
use sph::core::scene::Scene;
use tiny_skia::{Color, Paint, Pixmap};

/// The fixed framing of a 3D run.
pub struct View {
    camera: Camera,
    width: u32,
    height: u32,
    radius: f64,
    shell: Vec<(f32, f32)>,
}

impl View {
    /// Frames the particles of every frame and the container near them.
    pub fn new(
        scene: &Scene,
        frames: &[Frame],
        width: u32,
        height: u32,
        args: &RenderArgs,
    ) -> Result<Self, CliError> {
        let sdf: SdfTree<f64, 3> = scene
            .boundary
            .geometry
            .build()
            .map_err(|e| input(format!("scene.toml: {e}")))?;
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in frames.iter().flat_map(|f| &f.positions) {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if !lo[0].is_finite() {
            return Err(input("the frames hold no particles"));
        }
        // The container's surface, sampled in a cube a little larger than
        // the particles' extent (containers that go on for ever, like the
        // bowl's flat top, are drawn only near the fluid).
        let c: [f64; 3] = std::array::from_fn(|k| 0.5 * (lo[k] + hi[k]));
        let ext = (0..3)
            .map(|k| hi[k] - lo[k])
            .fold(scene.physics.smoothing_length, f64::max);
        let half = 0.7 * ext + 2.0 * scene.physics.smoothing_length;
        let n = 56usize;
        let cell = 2.0 * half / n as f64;
        let mut surface = Vec::new();
        for k in 0..n * n * n {
            let idx = [k % n, (k / n) % n, k / (n * n)];
            let p: [f64; 3] = std::array::from_fn(|d| c[d] - half + (idx[d] as f64 + 0.5) * cell);
            if sdf.distance(&Vector3::from(p)).abs() < 0.5 * cell {
                surface.push(p);
            }
        }
        let mut wlo = lo;
        let mut whi = hi;
        for p in &surface {
            for k in 0..3 {
                wlo[k] = wlo[k].min(p[k]);
                whi[k] = whi[k].max(p[k]);
            }
        }
        let target: [f64; 3] = std::array::from_fn(|k| 0.5 * (wlo[k] + whi[k]));
        let radius = 0.5
            * (0..3)
                .map(|k| (whi[k] - wlo[k]).powi(2))
                .sum::<f64>()
                .sqrt();
        let dir = match &args.camera_dir {
            Some(s) => parse_dir(s)?,
            None => [1.0, 0.8, 1.6],
        };
        if !(args.fov > 5.0 && args.fov < 170.0) {
            return Err(input(format!(
                "--fov {}: must be between 5 and 170 degrees",
                args.fov
            )));
        }
        let camera = Camera::framing(target, radius, dir, args.fov, width, height);
        let shell = surface
            .iter()
            .filter_map(|p| camera.project(*p))
            .map(|(x, y, _)| (x, y))
            .collect();
        let r = 0.45
            * scene
                .fluid
                .first()
                .map_or(scene.physics.smoothing_length, |b| {
                    b.spacing.min(scene.physics.smoothing_length)
                });
        Ok(Self {
            camera,
            width,
            height,
            radius: r,
            shell,
        })
    }

    /// Draws one frame.
    pub fn draw(&self, frame: &Frame, values: &[f64], range: &Range) -> Result<Image, CliError> {
        let mut pixmap = Pixmap::new(self.width, self.height).ok_or_else(|| input("image size"))?;
        pixmap.fill(Color::WHITE);
        let mut paint = Paint {
            anti_alias: true,
            ..Paint::default()
        };
        paint.set_color_rgba8(90, 90, 90, 70);
        for &(x, y) in &self.shell {
            fill_disc(&mut pixmap, &paint, x, y, 1.2);
        }
        let mut order: Vec<(f32, f32, f64, usize)> = frame
            .positions
            .iter()
            .enumerate()
            .filter_map(|(k, p)| self.camera.project(*p).map(|(x, y, z)| (x, y, z, k)))
            .collect();
        // Far to near: nearer particles paint over farther ones.
        order.sort_by(|a, b| b.2.total_cmp(&a.2));
        for (x, y, z, k) in order {
            let r = ((self.radius * self.camera.scale_at(z)) as f32).max(0.8);
            let c = range.colour(values[k]);
            let shade = |f: f32| c.map(|v| (f32::from(v) * f).min(255.0) as u8);
            for (rr, col, dx) in [
                (r, shade(0.6), 0.0),
                (0.8 * r, shade(1.0), -0.1 * r),
                (0.35 * r, shade(1.35), -0.3 * r),
            ] {
                paint.set_color_rgba8(col[0], col[1], col[2], 255);
                fill_disc(&mut pixmap, &paint, x + dx, y + dx, rr);
            }
        }
        Ok(finish(pixmap, range, frame.time))
    }
}

fn parse_dir(s: &str) -> Result<[f64; 3], CliError> {
    let v: Vec<f64> = s.split(',').filter_map(|c| c.trim().parse().ok()).collect();
    match v.as_slice() {
        [x, y, z]
            if x.is_finite() && y.is_finite() && z.is_finite() && (x * x + y * y + z * z) > 0.0 =>
        {
            Ok([*x, *y, *z])
        }
        _ => Err(input(format!(
            "--camera-dir {s}: expected three numbers x,y,z, not all zero"
        ))),
    }
}
